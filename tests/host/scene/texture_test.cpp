#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "host/core/image_io.h"
#include "host/scene/texture.h"
#include "tests/support/input_error.h"
#include "tests/support/temp_dir.h"

namespace {

// A texture built in code: `texels` rows top to bottom.
zrak::Texture make(int w, int h, int channels, std::vector<float> texels,
                   zrak::TextureWrap wrap = zrak::TextureWrap::kRepeat) {
  zrak::Texture t;
  t.path = "<test>";
  t.width = w;
  t.height = h;
  t.channels = channels;
  t.texels = std::move(texels);
  t.wrap = wrap;
  return t;
}

float grey_at(const zrak::Texture& t, float u, float v) {
  const zrak::Vec3 c = zrak::sample_bilinear(t, {u, v});
  CHECK(c.x == c.y);
  CHECK(c.y == c.z);
  return c.x;
}

// The sRGB decoding curve (IEC 61966-2-1), written out here on its own.
double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double linear_to_srgb(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055; }

}  // namespace

TEST_CASE("Bilinear: a 2x2 texture at texel centres and midpoints, v = 0 at the bottom row", "[scene]") {
  // Rows top to bottom: top (a=1, b=2), bottom (c=4, d=8).
  const zrak::Texture t = make(2, 2, 1, {1, 2, 4, 8}, zrak::TextureWrap::kClamp);
  // Texel centres at (i + 0.5) / 2: 0.25 and 0.75; v = 0.25 is the bottom row.
  CHECK(grey_at(t, 0.25f, 0.25f) == 4.0f);
  CHECK(grey_at(t, 0.75f, 0.25f) == 8.0f);
  CHECK(grey_at(t, 0.25f, 0.75f) == 1.0f);
  CHECK(grey_at(t, 0.75f, 0.75f) == 2.0f);
  // Midpoints between centres: means of 2, and of all 4 at the middle.
  CHECK(grey_at(t, 0.5f, 0.25f) == Approx(6.0f));
  CHECK(grey_at(t, 0.5f, 0.75f) == Approx(1.5f));
  CHECK(grey_at(t, 0.25f, 0.5f) == Approx(2.5f));
  CHECK(grey_at(t, 0.5f, 0.5f) == Approx(3.75f));
  // A quarter of the way from the bottom-left centre to the right one: 4 + 0.25 · (8 - 4).
  CHECK(grey_at(t, 0.375f, 0.25f) == Approx(5.0f));
}

TEST_CASE("Bilinear: repeat, clamp and mirror at u = -0.25 and u = 1.25", "[scene]") {
  // One row of 4 texels 1, 2, 4, 8; centres at u = 0.125, 0.375, 0.625, 0.875.
  // u = -0.25 is x = -1.5 texels: halfway between texels -2 and -1; u = 1.25 between 4 and 5.
  const std::vector<float> row = {1, 2, 4, 8};
  const float v = 0.5f;
  SECTION("repeat: -2, -1 are texels 2, 3; 4, 5 are 0, 1") {
    const zrak::Texture t = make(4, 1, 1, row, zrak::TextureWrap::kRepeat);
    CHECK(grey_at(t, -0.25f, v) == Approx(6.0f));
    CHECK(grey_at(t, 1.25f, v) == Approx(1.5f));
    CHECK(grey_at(t, 0.0f, v) == Approx(4.5f));  // the seam: halfway between texels 3 and 0
  }
  SECTION("clamp: the edge texels") {
    const zrak::Texture t = make(4, 1, 1, row, zrak::TextureWrap::kClamp);
    CHECK(grey_at(t, -0.25f, v) == 1.0f);
    CHECK(grey_at(t, 1.25f, v) == 8.0f);
    CHECK(grey_at(t, 0.0f, v) == 1.0f);
  }
  SECTION("mirror: -2, -1 are texels 1, 0; 4, 5 are 3, 2") {
    const zrak::Texture t = make(4, 1, 1, row, zrak::TextureWrap::kMirror);
    CHECK(grey_at(t, -0.25f, v) == Approx(1.5f));
    CHECK(grey_at(t, 1.25f, v) == Approx(6.0f));
    CHECK(grey_at(t, 0.0f, v) == 1.0f);
  }
  SECTION("far outside, repeat and mirror are periodic") {
    const zrak::Texture r = make(4, 1, 1, row, zrak::TextureWrap::kRepeat);
    CHECK(grey_at(r, 100.375f, v) == Approx(2.0f));
    CHECK(grey_at(r, -99.625f, v) == Approx(2.0f));
    const zrak::Texture m = make(4, 1, 1, row, zrak::TextureWrap::kMirror);
    CHECK(grey_at(m, 100.375f, v) == Approx(2.0f));  // period 2
    CHECK(grey_at(m, 101.375f, v) == Approx(4.0f));  // mirrored: 1 - 0.375 = 0.625
  }
}

TEST_CASE("Bilinear: RGB interpolates per channel — greyscale fills all three", "[scene]") {
  // 2x1 RGB: red, then blue.
  const zrak::Texture rgb = make(2, 1, 3, {1, 0, 0, 0, 0, 1}, zrak::TextureWrap::kClamp);
  const zrak::Vec3 mid = zrak::sample_bilinear(rgb, {0.5f, 0.5f});
  CHECK(mid.x == Approx(0.5f));
  CHECK(mid.y == 0.0f);
  CHECK(mid.z == Approx(0.5f));
  const zrak::Texture grey = make(2, 1, 1, {0.2f, 0.6f}, zrak::TextureWrap::kClamp);
  CHECK(grey_at(grey, 0.5f, 0.5f) == Approx(0.4f));
}

TEST_CASE("load_texture: an sRGB PNG becomes linear, rows top to bottom, grey is the mean", "[scene]") {
  zrak::test::TempDir dir;
  // 1x2: top row (0.5, 0.2, 0.05), bottom row (0, 0, 1). Written as 8-bit sRGB.
  zrak::write_image(dir.file("t.png"), 1, 2, {0.5f, 0.2f, 0.05f, 0.0f, 0.0f, 1.0f});
  // Expected: the 8-bit code the writer must store, decoded again.
  auto stored = [](double linear) { return srgb_to_linear(std::round(255 * linear_to_srgb(linear)) / 255); };

  const zrak::Texture t = zrak::load_texture(dir.file("t.png"), 3, zrak::TextureWrap::kClamp);
  REQUIRE(t.width == 1);
  REQUIRE(t.height == 2);
  REQUIRE(t.channels == 3);
  CHECK(t.texels[0] == Approx(stored(0.5)).margin(1e-6));
  CHECK(t.texels[1] == Approx(stored(0.2)).margin(1e-6));
  CHECK(t.texels[2] == Approx(stored(0.05)).margin(1e-6));
  CHECK(t.texels[0] == Approx(0.5).margin(0.005));  // linear, not the sRGB code 188/255
  // v = 0.25 is the bottom row: blue.
  const zrak::Vec3 bottom = zrak::sample_bilinear(t, {0.5f, 0.25f});
  CHECK(bottom.z == Approx(1.0f));
  CHECK(bottom.x == 0.0f);

  const zrak::Texture g = zrak::load_texture(dir.file("t.png"), 1);
  REQUIRE(g.channels == 1);
  REQUIRE(g.texels.size() == 2);
  CHECK(g.texels[0] == Approx((stored(0.5) + stored(0.2) + stored(0.05)) / 3).margin(1e-6));
  CHECK(g.texels[1] == Approx(1.0 / 3).margin(1e-6));
}

TEST_CASE("load_texture: an EXR keeps its float values", "[scene]") {
  zrak::test::TempDir dir;
  zrak::write_image(dir.file("t.exr"), 1, 1, {2.5f, 0.125f, 7.0f});
  const zrak::Texture t = zrak::load_texture(dir.file("t.exr"), 3);
  CHECK(t.texels == std::vector<float>{2.5f, 0.125f, 7.0f});
}

TEST_CASE("load_texture: missing and corrupt files are InputErrors naming them", "[scene]") {
  zrak::test::TempDir dir;
  std::string msg = zrak::test::input_error([&] { zrak::load_texture(dir.file("none.png"), 3); });
  CHECK_THAT(msg, Catch::Contains(dir.file("none.png")));
  std::ofstream(dir.file("bad.png"), std::ios::binary) << "\x89PNG not really";
  msg = zrak::test::input_error([&] { zrak::load_texture(dir.file("bad.png"), 1); });
  CHECK_THAT(msg, Catch::Contains(dir.file("bad.png")));
}

TEST_CASE("add_texture: one entry per file, channel count and wrap mode", "[scene]") {
  zrak::test::TempDir dir;
  zrak::write_image(dir.file("t.png"), 1, 1, {1, 1, 1});
  zrak::Scene scene;
  const int a = zrak::add_texture(scene, dir.file("t.png"), 3);
  CHECK(zrak::add_texture(scene, (dir.path() / "." / "t.png").string(), 3) == a);
  const int grey = zrak::add_texture(scene, dir.file("t.png"), 1);
  const int clamped = zrak::add_texture(scene, dir.file("t.png"), 3, zrak::TextureWrap::kClamp);
  CHECK(grey != a);
  CHECK(clamped != a);
  CHECK(clamped != grey);
  CHECK(scene.textures.size() == 3);
  CHECK(scene.textures[size_t(clamped)].wrap == zrak::TextureWrap::kClamp);
}

// --- Mip-maps and the ray-cone level of detail ---

TEST_CASE("Mip chain: level sizes halve, rounding down, never below 1, down to 1x1", "[scene]") {
  CHECK(zrak::mip_level_count(1, 1) == 1);
  CHECK(zrak::mip_level_count(2, 1) == 2);
  CHECK(zrak::mip_level_count(8, 8) == 4);
  CHECK(zrak::mip_level_count(5, 3) == 3);    // 5×3, 2×1, 1×1
  CHECK(zrak::mip_level_count(16, 7) == 5);   // 16×7, 8×3, 4×1, 2×1, 1×1
  CHECK(zrak::mip_level_count(1, 300) == 9);  // 1×300, 1×150, 1×75, 1×37, 1×18, 1×9, 1×4, 1×2, 1×1
  zrak::Texture t = make(16, 7, 1, std::vector<float>(16 * 7, 0.25f));
  zrak::build_mip_levels(t);
  const int sizes[][2] = {{8, 3}, {4, 1}, {2, 1}, {1, 1}};
  REQUIRE(t.mips.size() == 4);
  for (size_t k = 0; k < t.mips.size(); ++k) {
    CAPTURE(k);
    CHECK(t.mips[k].width == sizes[k][0]);
    CHECK(t.mips[k].height == sizes[k][1]);
    CHECK(t.mips[k].texels == std::vector<float>(size_t(sizes[k][0] * sizes[k][1]), 0.25f));
  }
  // Loading builds the chain; a texture built in code has none until asked.
  const zrak::Texture loaded = zrak::make_texture("<rgb>", 4, 2, std::vector<float>(24, 0.5f), 3);
  CHECK(loaded.mips.size() == 2);
  CHECK(make(4, 2, 3, std::vector<float>(24, 0.5f)).mips.empty());
}

TEST_CASE("Mip chain: even sizes average 2x2 blocks, odd sizes the polyphase box", "[scene]") {
  // 4×2 RGB: level 1 is 2×1, each texel the mean of a 2×2 block (rows top to bottom).
  zrak::Texture rgb = make(4, 2, 3, {1, 0, 0, 3, 0, 0, 0, 8, 0, 0, 0, 4,  //
                                     5, 0, 0, 7, 0, 0, 0, 0, 0, 0, 4, 0});
  zrak::build_mip_levels(rgb);
  REQUIRE(rgb.mips.size() == 2);
  CHECK(rgb.mips[0].texels == std::vector<float>{4, 0, 0, 0, 3, 1});  // (1+3+5+7)/4; (8+4)/4, 4/4
  CHECK(rgb.mips[1].texels == std::vector<float>{2, 1.5f, 0.5f});
  // 5×1 grey: m = 2 texels, weights (2, 2, 1)/5 and (1, 2, 2)/5; then 1×1, the mean of all.
  zrak::Texture odd = make(5, 1, 1, {10, 20, 30, 40, 50});
  zrak::build_mip_levels(odd);
  REQUIRE(odd.mips.size() == 2);
  CHECK(odd.mips[0].texels[0] == Approx((2 * 10 + 2 * 20 + 30) / 5.0));  // 18
  CHECK(odd.mips[0].texels[1] == Approx((30 + 2 * 40 + 2 * 50) / 5.0));  // 42
  CHECK(odd.mips[1].texels[0] == Approx(30.0));
  // 3×3: one texel, each of the nine weighing 1/9: the mean.
  zrak::Texture nine = make(3, 3, 1, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  zrak::build_mip_levels(nine);
  REQUIRE(nine.mips.size() == 1);
  CHECK(nine.mips[0].texels[0] == Approx(5.0));
  // Any shape: every level keeps the texture's mean.
  zrak::Texture any = make(7, 5, 1, {});
  for (int i = 0; i < 35; ++i) any.texels.push_back(std::fmod(i * 0.618f, 1.0f));
  double mean = 0;
  for (const float v : any.texels) mean += v / 35.0;
  zrak::build_mip_levels(any);
  for (const zrak::TextureLevel& l : any.mips) {
    double m = 0;
    for (const float v : l.texels) m += v / double(l.texels.size());
    CHECK(m == Approx(mean).epsilon(1e-5));
  }
}

TEST_CASE("Trilinear: lod <= 0 is level-0 bilinear bit for bit, between levels a blend", "[scene]") {
  zrak::Texture t = make(8, 4, 1, {});
  for (int i = 0; i < 32; ++i) t.texels.push_back(float((i * 7) % 11) / 10.0f);
  zrak::build_mip_levels(t);
  REQUIRE(t.mips.size() == 3);  // 4×2, 2×1, 1×1
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (const float u : {0.03f, 0.4f, 0.77f, -1.3f})
    for (const float v : {0.1f, 0.5f, 0.93f}) {
      CAPTURE(u, v);
      const zrak::Vec3 level0 = zrak::sample_bilinear(t, {u, v});
      for (const float lod : {0.0f, -0.5f, -inf, nan}) CHECK(zrak::sample_trilinear(t, {u, v}, lod) == level0);
      CHECK(zrak::sample_trilinear(t, {u, v}, 1.0f) == zrak::sample_level(t, 1, {u, v}));
      const zrak::Vec3 blend = zrak::sample_trilinear(t, {u, v}, 1.25f);
      const zrak::Vec3 expect = 0.75f * zrak::sample_level(t, 1, {u, v}) + 0.25f * zrak::sample_level(t, 2, {u, v});
      CHECK(blend.x == Approx(expect.x).margin(1e-6));
      // At or past the last level: the 1×1 level, the mean, everywhere.
      CHECK(zrak::sample_trilinear(t, {u, v}, 3.0f) == zrak::Vec3(t.mips[2].texels[0]));
      CHECK(zrak::sample_trilinear(t, {u, v}, inf) == zrak::Vec3(t.mips[2].texels[0]));
    }
  // Without mips every lod is level 0.
  zrak::Texture flat = make(8, 4, 1, t.texels);
  CHECK(zrak::sample_trilinear(flat, {0.3f, 0.6f}, 5.0f) == zrak::sample_bilinear(flat, {0.3f, 0.6f}));
}

TEST_CASE("Ray-cone level of detail on a hand-computed case", "[scene]") {
  // uv triangle (0,0) (1,0) (0,1): twice its area is 1; the world triangle (0,0,0) (2,0,0)
  // (0,2,0): twice its area is 4. A cone 0.01 wide meeting it at cos 0.5:
  //   0.5 log2(1 / 4) + log2(0.01 / 0.5) = -1 + log2(0.02) = -6.643856.
  const float lod = zrak::cone_lod({0, 0}, {1, 0}, {0, 1}, 4.0f, 0.01f, 0.5f);
  CHECK(lod == Approx(-1.0 + std::log2(0.02)).margin(1e-5));
  CHECK(zrak::cone_lod({0, 0}, {1, 0}, {0, 1}, 4.0f, -0.01f, -0.5f) == lod);  // magnitudes
  // In a 256×256 texture scaled (2, -1): + 0.5 log2(65536 · 2) = + 8.5, so λ = 1.856144.
  // Checked another way: the footprint is 0.01 / 0.5 = 0.02 units long on the triangle; a
  // unit holds 256 texels along u (2 repeats over 2 units) and 128 along v, sqrt(256 · 128)
  // = 181.02 on average, so it covers 3.620 texels, and log2(3.620) = 1.856.
  zrak::Texture t = make(256, 256, 1, std::vector<float>(256 * 256, 0.0f));
  CHECK(zrak::texture_lod(t, {2.0f, -1.0f}, lod) == Approx(8.5 - 1.0 + std::log2(0.02)).margin(1e-5));
  // Degenerate uvs (all the same): -inf, level 0.
  CHECK(zrak::cone_lod({0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}, 4.0f, 0.01f, 0.5f) ==
        -std::numeric_limits<float>::infinity());
}
