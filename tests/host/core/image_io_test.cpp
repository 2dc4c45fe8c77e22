// Image files through OpenImageIO: sRGB 8-bit and float formats, atomic replacement, errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "host/core/check.h"
#include "host/core/image_io.h"
#include "tests/support/input_error.h"
#include "tests/support/temp_dir.h"

namespace fs = std::filesystem;
using zrak::test::input_error;
using zrak::test::TempDir;

namespace {

// The sRGB curve written out again, independently of image_io.cpp.
float srgb_encode(float c) {
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

}  // namespace

namespace {

// A 4×3 ramp over [0, 1] with a distinct value in every channel.
std::vector<float> ramp_image() {
  std::vector<float> rgb(4 * 3 * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = float(i) / float(rgb.size() - 1);
  return rgb;
}

}  // namespace

TEST_CASE("PNG stores sRGB-encoded 8-bit values and reads back linear", "[image]") {
  TempDir dir;
  const std::string path = dir.file("ramp.png");
  const std::vector<float> rgb = ramp_image();
  zrak::write_image(path, 4, 3, rgb);
  CHECK(dir.entries() == 1);

  int w = 0, h = 0;
  const std::vector<float> back = zrak::read_image(path, w, h);
  CHECK(w == 4);
  CHECK(h == 3);
  REQUIRE(back.size() == rgb.size());
  // One 8-bit step is 1/255 in the encoded values; in linear terms a step is wider near white.
  for (size_t i = 0; i < rgb.size(); ++i) {
    INFO("channel value " << i);
    CHECK(std::abs(srgb_encode(back[i]) - srgb_encode(rgb[i])) <= 1.0f / 255.0f);
  }
}

TEST_CASE("8-bit output uses the exact piecewise sRGB curve, clamped and rounded", "[image]") {
  TempDir dir;
  const std::string path = dir.file("codes.png");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Linear value → expected code: 0.5 is 188 on the sRGB curve (a 2.2 power gives 186);
  // 0.001 is on the linear toe (12.92 × 0.001 × 255 = 3.29).
  const std::vector<float> rgb = {0.5f, 0.18f, 0.001f, 0.0f, 1.0f, 7.0f, -1.0f, nan, 0.0031308f};
  const std::vector<int> codes = {188, 118, 3, 0, 255, 255, 0, 0, 10};
  zrak::write_image(path, 3, 1, rgb);

  auto in = OIIO::ImageInput::open(path);
  REQUIRE(in);
  std::vector<uint8_t> raw(9);
  REQUIRE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, raw.data()));
  for (size_t i = 0; i < codes.size(); ++i) {
    INFO("value " << rgb[i]);
    CHECK(int(raw[i]) == codes[i]);
  }
}

TEST_CASE("EXR stores float exactly, also outside 0..1", "[image]") {
  TempDir dir;
  const std::string path = dir.file("ramp.exr");
  std::vector<float> rgb = ramp_image();
  rgb[0] = 123.456f;
  rgb[1] = -0.25f;
  rgb[2] = 1e-7f;
  zrak::write_image(path, 4, 3, rgb);
  int w = 0, h = 0;
  CHECK(zrak::read_image(path, w, h) == rgb);
  CHECK(w == 4);
  CHECK(h == 3);
}

TEST_CASE("writing over an existing image replaces it whole", "[image]") {
  TempDir dir;
  for (const char* name : {"out.png", "out.exr"}) {
    const std::string path = dir.file(name);
    zrak::write_image(path, 4, 3, ramp_image());
    zrak::write_image(path, 1, 2, {1, 0, 0, 0, 0, 1});
    int w = 0, h = 0;
    const std::vector<float> back = zrak::read_image(path, w, h);
    CHECK(w == 1);
    CHECK(h == 2);
    CHECK(back == std::vector<float>{1, 0, 0, 0, 0, 1});  // 0 and 1 are exact in 8-bit too
  }
  CHECK(dir.entries() == 2);  // no temporary files left
}

TEST_CASE("image errors name the file", "[image]") {
  TempDir dir;
  SECTION("writing into a missing directory") {
    const std::string path = dir.file("no-such-dir/out.png");
    try {
      zrak::write_image(path, 1, 1, {0, 0, 0});
      FAIL("did not throw");
    } catch (const zrak::Error& e) {
      CHECK_THAT(e.what(), Catch::StartsWith(path + ": "));
      CHECK_THAT(e.what(), Catch::Contains("does not exist"));
    }
  }
  SECTION("pixel count that does not match the size") {
    const std::string path = dir.file("short.png");
    CHECK_THROWS_AS(zrak::write_image(path, 2, 2, {0, 0, 0}), zrak::Error);
    CHECK(dir.entries() == 0);
  }
  SECTION("reading a missing file") {
    const std::string path = dir.file("missing.png");
    int w = 0, h = 0;
    const std::string msg = input_error([&] { zrak::read_image(path, w, h); });
    CHECK_THAT(msg, Catch::StartsWith(path + ": "));
  }
  SECTION("reading a file that is not an image") {
    const std::string path = dir.file("text.png");
    std::ofstream(path, std::ios::binary) << "this is not a PNG\n";
    int w = 0, h = 0;
    CHECK_THAT(input_error([&] { zrak::read_image(path, w, h); }), Catch::StartsWith(path + ": "));
  }
}
