// Image files through OpenImageIO: sRGB 8-bit and float formats, atomic replacement, errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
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

TEST_CASE("PFM stores float exactly, rows bottom to top, as OpenImageIO reads it", "[image]") {
  TempDir dir;
  const std::string path = dir.file("ramp.pfm");
  std::vector<float> rgb = ramp_image();
  rgb[0] = 123.456f;
  rgb[1] = -0.25f;
  rgb[2] = 1e-7f;
  zrak::write_image(path, 4, 3, rgb);
  int w = 0, h = 0;
  CHECK(zrak::read_image(path, w, h) == rgb);
  CHECK(w == 4);
  CHECK(h == 3);

  // The file's own bytes: the header, then the bottom row (y = 2) first.
  std::ifstream f(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::string header = "PF\n4 3\n-1.0\n";
  REQUIRE(bytes.size() == header.size() + rgb.size() * 4);
  CHECK(bytes.substr(0, header.size()) == header);
  float first = 0.0f;
  std::memcpy(&first, bytes.data() + header.size(), 4);
  CHECK(first == rgb[2 * 4 * 3]);

  // OpenImageIO, an independent reader, sees the same pixels.
  auto in = OIIO::ImageInput::open(path);
  REQUIRE(in);
  std::vector<float> oiio(rgb.size());
  REQUIRE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, oiio.data()));
  CHECK(oiio == rgb);
}

TEST_CASE("PFM: big-endian and grey files read, and a malformed one is one error naming the file", "[image]") {
  TempDir dir;
  const auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir.file(name), std::ios::binary) << bytes;
    return dir.file(name);
  };
  int w = 0, h = 0;
  // 2 × 1 grey, big-endian: 1.0 (3f800000) and -2.0 (c0000000).
  const std::string grey = write("grey.pfm", std::string("Pf\n2 1\n1\n") + std::string("\x3f\x80\0\0\xc0\0\0\0", 8));
  CHECK(zrak::read_image(grey, w, h) == std::vector<float>{1, 1, 1, -2, -2, -2});
  CHECK(w == 2);
  CHECK(h == 1);

  const std::string short_pixels = write("short.pfm", "PF\n2 2\n-1\n" + std::string(40, '\0'));
  CHECK_THAT(input_error([&] { zrak::read_image(short_pixels, w, h); }),
             Catch::StartsWith(short_pixels + ": ") && Catch::Contains("has 48 bytes of pixels, this one 40"));
  const std::string no_scale = write("noscale.pfm", "PF\n2 2\n");
  CHECK_THAT(input_error([&] { zrak::read_image(no_scale, w, h); }), Catch::Contains("ends before its scale"));
  const std::string zero_scale = write("zero.pfm", "PF\n1 1\n0\n" + std::string(12, '\0'));
  CHECK_THAT(input_error([&] { zrak::read_image(zero_scale, w, h); }), Catch::Contains("is not a non-zero number"));
  const std::string huge = write("huge.pfm", "PF\n100000 100000\n-1\n");
  CHECK_THAT(input_error([&] { zrak::read_image(huge, w, h); }), Catch::Contains("more than zrak reads"));
  const std::string other = write("other.pfm", "P6\n1 1\n255\n\0\0\0");
  CHECK_THAT(input_error([&] { zrak::read_image(other, w, h); }), Catch::Contains("not a PFM file"));
}

TEST_CASE("PPM: BART's 60 textures read as OpenImageIO read them, bit for bit", "[image]") {
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(ZRAK_SOURCE_DIR "/scenes/bart")) {
    if (entry.path().extension() != ".ppm") continue;
    const std::string path = entry.path().string();
    CAPTURE(path);
    ++files;
    int w = 0, h = 0;
    const std::vector<float> ours = zrak::read_image(path, w, h);
    auto in = OIIO::ImageInput::open(path);
    REQUIRE(in);
    const OIIO::ImageSpec& spec = in->spec();
    REQUIRE(spec.nchannels == 3);
    CHECK(spec.width == w);
    CHECK(spec.height == h);
    std::vector<float> theirs(size_t(spec.width) * size_t(spec.height) * 3);
    REQUIRE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, theirs.data()));
    for (float& v : theirs) v = zrak::srgb_to_linear(v);  // what zrak made of OpenImageIO's values
    REQUIRE(ours.size() == theirs.size());
    // Counted, not compared as vectors: Catch would print millions of values.
    size_t differing = 0, first = 0;
    for (size_t i = ours.size(); i-- > 0;)
      if (ours[i] != theirs[i]) ++differing, first = i;
    INFO("first differing value " << first << ": " << ours[first] << " vs " << theirs[first]);
    CHECK(differing == 0);
  }
  CHECK(files == 60);
}

TEST_CASE("PGM and PPM: comments, grey and 16-bit samples read, and a malformed file is one error naming the file",
          "[image]") {
  TempDir dir;
  const auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir.file(name), std::ios::binary) << bytes;
    return dir.file(name);
  };
  int w = 0, h = 0;
  const std::string grey = write("grey.pgm", std::string("P5 # a comment\n2 1\n# another\n255\n\xff\0", 35));
  CHECK(zrak::read_image(grey, w, h) == std::vector<float>{1, 1, 1, 0, 0, 0});
  CHECK(w == 2);
  CHECK(h == 1);
  // 16-bit, big-endian: 1000 of 1000 is 1, 0 is 0.
  const std::string deep = write("deep.ppm", std::string("P6\n1 1\n1000\n\x03\xe8\0\0\x03\xe8", 18));
  CHECK(zrak::read_image(deep, w, h) == std::vector<float>{1, 0, 1});

  const std::string short_samples = write("short.ppm", "P6\n2 2\n255\n" + std::string(11, '\0'));
  CHECK_THAT(input_error([&] { zrak::read_image(short_samples, w, h); }),
             Catch::StartsWith(short_samples + ": ") && Catch::Contains("needs 12 bytes of samples, this one has 11"));
  const std::string ascii = write("ascii.ppm", "P3\n1 1\n255\n0 0 0\n");
  CHECK_THAT(input_error([&] { zrak::read_image(ascii, w, h); }), Catch::Contains("not a binary PGM or PPM file"));
  const std::string no_max = write("nomax.ppm", "P6\n1 1\n");
  CHECK_THAT(input_error([&] { zrak::read_image(no_max, w, h); }), Catch::Contains("largest value is not a whole number"));
  const std::string above = write("above.pgm", std::string("P5\n1 1\n100\n\xc8", 12));
  CHECK_THAT(input_error([&] { zrak::read_image(above, w, h); }), Catch::Contains("is 200, above the largest value 100"));
  const std::string huge = write("huge.ppm", "P6\n100000 100000\n255\n");
  CHECK_THAT(input_error([&] { zrak::read_image(huge, w, h); }), Catch::Contains("more than zrak reads"));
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
