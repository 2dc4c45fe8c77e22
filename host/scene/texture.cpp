#include "host/scene/texture.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "host/core/check.h"
#include "host/core/image_io.h"

namespace zrak {
namespace {

namespace fs = std::filesystem;

// Two spellings of one file ("a/../t.png", "./t.png") are one texture.
std::string same_file_key(const std::string& path) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  return (ec ? fs::path(path) : abs).lexically_normal().string();
}

// A coordinate brought into a small range first, so that huge or negative values give small
// texel indices (no integer overflow); NaN samples the first texel rather than anything undefined.
float reduce_coordinate(float t, TextureWrap wrap) {
  if (!std::isfinite(t)) return 0.0f;
  switch (wrap) {
    case TextureWrap::kRepeat: return t - std::floor(t);
    case TextureWrap::kMirror: return t - 2.0f * std::floor(0.5f * t);  // period 2
    case TextureWrap::kClamp: return std::clamp(t, -1.0f, 2.0f);
  }
  return t;
}

// A texel index (possibly outside 0 … n-1) mapped into the texture by the wrap mode.
int wrap_index(int i, int n, TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::kRepeat: return ((i % n) + n) % n;
    case TextureWrap::kClamp: return std::clamp(i, 0, n - 1);
    case TextureWrap::kMirror: {
      const int m = ((i % (2 * n)) + 2 * n) % (2 * n);
      return m < n ? m : 2 * n - 1 - m;
    }
  }
  return 0;
}

// One level's texels as the sampler sees them.
struct LevelView {
  int width, height, channels;
  const float* texels;
};

Vec3 texel(const LevelView& t, int x, int row) {
  const size_t i = (size_t(row) * size_t(t.width) + size_t(x)) * size_t(t.channels);
  return t.channels == 1 ? Vec3(t.texels[i]) : Vec3(t.texels[i], t.texels[i + 1], t.texels[i + 2]);
}

Vec3 bilinear(const LevelView& t, TextureWrap wrap, const Vec2& uv) {
  // Continuous texel coordinates: centres at integers. y counts rows from the bottom (v = 0).
  const float x = reduce_coordinate(uv.x, wrap) * float(t.width) - 0.5f;
  const float y = reduce_coordinate(uv.y, wrap) * float(t.height) - 0.5f;
  const float x0f = std::floor(x), y0f = std::floor(y);
  const float fx = x - x0f, fy = y - y0f;
  const int x0 = int(x0f), y0 = int(y0f);

  // The four nearest texel centres, each wrapped on its own; rows are stored top to bottom.
  const int xa = wrap_index(x0, t.width, wrap);
  const int xb = wrap_index(x0 + 1, t.width, wrap);
  const int ra = t.height - 1 - wrap_index(y0, t.height, wrap);
  const int rb = t.height - 1 - wrap_index(y0 + 1, t.height, wrap);
  const Vec3 bottom = (1.0f - fx) * texel(t, xa, ra) + fx * texel(t, xb, ra);
  const Vec3 top = (1.0f - fx) * texel(t, xa, rb) + fx * texel(t, xb, rb);
  return (1.0f - fy) * bottom + fy * top;
}

LevelView level_view(const Texture& t, int level) {
  if (level == 0) return {t.width, t.height, t.channels, t.texels.data()};
  const TextureLevel& l = t.mips[size_t(level - 1)];
  return {l.width, l.height, t.channels, l.texels.data()};
}

// The box filter's taps along one axis: output texel i of a level of size m made from a
// level of size n (n = 2m, 2m + 1, or n = m = 1). Up to three (source index, weight) pairs.
struct Taps {
  int first = 0, count = 0;
  float weight[3] = {0.0f, 0.0f, 0.0f};
};

Taps box_taps(int i, int n) {
  Taps t;
  if (n == 1) {
    t.count = 1, t.weight[0] = 1.0f;
  } else if (n % 2 == 0) {
    t.first = 2 * i, t.count = 2, t.weight[0] = t.weight[1] = 0.5f;
  } else {
    const int m = n / 2;
    t.first = 2 * i, t.count = 3;
    t.weight[0] = float(m - i) / float(n);
    t.weight[1] = float(m) / float(n);
    t.weight[2] = float(i + 1) / float(n);
  }
  return t;
}

}  // namespace

Texture make_texture(const std::string& path, int width, int height, const std::vector<float>& rgb,
                     int channels, TextureWrap wrap) {
  ZK_ASSERT(channels == 1 || channels == 3, "a texture has 1 or 3 channels");
  ZK_ASSERT(width > 0 && height > 0 && rgb.size() == size_t(width) * size_t(height) * 3,
            "RGB texels match the texture's size");
  Texture texture;
  texture.path = path;
  texture.wrap = wrap;
  texture.width = width;
  texture.height = height;
  texture.channels = channels;
  if (channels == 3) {
    texture.texels = rgb;
  } else {
    texture.texels.resize(rgb.size() / 3);
    for (size_t i = 0; i < texture.texels.size(); ++i)
      texture.texels[i] = (rgb[3 * i] + rgb[3 * i + 1] + rgb[3 * i + 2]) / 3.0f;
  }
  for (size_t i = 0; i < texture.texels.size(); ++i)
    if (!std::isfinite(texture.texels[i]))
      throw InputError(path, "texel " + std::to_string(i / size_t(channels)) +
                                 " (0-based, rows top to bottom) is not finite");
  build_mip_levels(texture);
  return texture;
}

Texture load_texture(const std::string& path, int channels, TextureWrap wrap, bool data) {
  // read_image gives linear RGB whatever the file holds (grey repeated, alpha dropped).
  int width = 0, height = 0;
  ImageRead how;
  how.srgb = !data;
  const std::vector<float> rgb = read_image_as(path, width, height, how);
  Texture t = make_texture(path, width, height, rgb, channels, wrap);
  t.data = data;
  return t;
}

int add_texture(Scene& scene, const std::string& path, int channels, TextureWrap wrap, bool data) {
  const std::string key = same_file_key(path);
  for (size_t i = 0; i < scene.textures.size(); ++i) {
    const Texture& t = scene.textures[i];
    if (t.channels == channels && t.wrap == wrap && t.data == data && same_file_key(t.path) == key)
      return static_cast<int>(i);
  }
  scene.textures.push_back(load_texture(path, channels, wrap, data));
  return static_cast<int>(scene.textures.size() - 1);
}

Vec3 sample_bilinear(const Texture& texture, const Vec2& uv) {
  ZK_ASSERT(texture.width > 0 && texture.height > 0 &&
                texture.texels.size() ==
                    size_t(texture.width) * size_t(texture.height) * size_t(texture.channels),
            "texture size matches its texels");
  return bilinear(level_view(texture, 0), texture.wrap, uv);
}

int mip_level_count(int width, int height) {
  int levels = 1;
  while (width > 1 || height > 1) width = std::max(1, width / 2), height = std::max(1, height / 2), ++levels;
  return levels;
}

void build_mip_levels(Texture& texture) {
  ZK_ASSERT(texture.width > 0 && texture.height > 0 && (texture.channels == 1 || texture.channels == 3) &&
                texture.texels.size() ==
                    size_t(texture.width) * size_t(texture.height) * size_t(texture.channels),
            "texture size matches its texels");
  texture.mips.clear();
  const int levels = mip_level_count(texture.width, texture.height);
  texture.mips.reserve(size_t(levels - 1));
  const size_t c = size_t(texture.channels);
  for (int k = 1; k < levels; ++k) {
    const LevelView src = level_view(texture, k - 1);
    TextureLevel dst;
    dst.width = std::max(1, src.width / 2);
    dst.height = std::max(1, src.height / 2);
    dst.texels.assign(size_t(dst.width) * size_t(dst.height) * c, 0.0f);
    for (int y = 0; y < dst.height; ++y) {
      const Taps ty = box_taps(y, src.height);
      for (int x = 0; x < dst.width; ++x) {
        const Taps tx = box_taps(x, src.width);
        float* out = &dst.texels[(size_t(y) * size_t(dst.width) + size_t(x)) * c];
        for (int b = 0; b < ty.count; ++b)
          for (int a = 0; a < tx.count; ++a) {
            const float w = ty.weight[b] * tx.weight[a];
            const float* in = &src.texels[(size_t(ty.first + b) * size_t(src.width) + size_t(tx.first + a)) * c];
            for (size_t ch = 0; ch < c; ++ch) out[ch] += w * in[ch];
          }
      }
    }
    texture.mips.push_back(std::move(dst));  // reserved: src's storage stays where it is
  }
}

Vec3 sample_level(const Texture& texture, int level, const Vec2& uv) {
  ZK_ASSERT(level >= 0 && size_t(level) <= texture.mips.size(), "mip level in range");
  return bilinear(level_view(texture, level), texture.wrap, uv);
}

Vec3 sample_trilinear(const Texture& texture, const Vec2& uv, float lod) {
  const int levels = 1 + static_cast<int>(texture.mips.size());
  if (!(lod > 0.0f) || levels == 1) return sample_bilinear(texture, uv);
  const float last = float(levels - 1);
  if (lod >= last) return sample_level(texture, levels - 1, uv);
  const float k = std::floor(lod);
  const float f = lod - k;
  const int level = int(k);
  const Vec3 a = sample_level(texture, level, uv), b = sample_level(texture, level + 1, uv);
  return (1.0f - f) * a + f * b;
}

float cone_lod(const Vec2& uv0, const Vec2& uv1, const Vec2& uv2, float world_area, float cone_width, float cos_nd) {
  const float e1u = uv1.x - uv0.x, e1v = uv1.y - uv0.y, e2u = uv2.x - uv0.x, e2v = uv2.y - uv0.y;
  const float uv_area = std::fabs(e1u * e2v - e2u * e1v);
  return 0.5f * std::log2(uv_area / world_area) + std::log2(std::fabs(cone_width) / std::fabs(cos_nd));
}

float texture_lod(const Texture& texture, const Vec2& uv_scale, float lod) {
  return lod + 0.5f * std::log2(float(texture.width) * float(texture.height) * std::fabs(uv_scale.x * uv_scale.y));
}

}  // namespace zrak
