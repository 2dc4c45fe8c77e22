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

Vec3 texel(const Texture& t, int x, int row) {
  const size_t i = (size_t(row) * size_t(t.width) + size_t(x)) * size_t(t.channels);
  return t.channels == 1 ? Vec3(t.texels[i]) : Vec3(t.texels[i], t.texels[i + 1], t.texels[i + 2]);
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
  // Continuous texel coordinates: centres at integers. y counts rows from the bottom (v = 0).
  const float x = reduce_coordinate(uv.x, texture.wrap) * float(texture.width) - 0.5f;
  const float y = reduce_coordinate(uv.y, texture.wrap) * float(texture.height) - 0.5f;
  const float x0f = std::floor(x), y0f = std::floor(y);
  const float fx = x - x0f, fy = y - y0f;
  const int x0 = int(x0f), y0 = int(y0f);

  // The four nearest texel centres, each wrapped on its own; rows are stored top to bottom.
  const int xa = wrap_index(x0, texture.width, texture.wrap);
  const int xb = wrap_index(x0 + 1, texture.width, texture.wrap);
  const int ra = texture.height - 1 - wrap_index(y0, texture.height, texture.wrap);
  const int rb = texture.height - 1 - wrap_index(y0 + 1, texture.height, texture.wrap);
  const Vec3 bottom = (1.0f - fx) * texel(texture, xa, ra) + fx * texel(texture, xb, ra);
  const Vec3 top = (1.0f - fx) * texel(texture, xa, rb) + fx * texel(texture, xb, rb);
  return (1.0f - fy) * bottom + fy * top;
}

}  // namespace zrak
