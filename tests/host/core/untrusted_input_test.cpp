// What zrak does with input it cannot trust (issue 11), at the API: animation times that are
// not numbers, files written through links and into devices, paths outside a read root,
// excerpts of a stranger's file in messages, glTF references, and image headers that claim
// more pixels than the file could hold. Each reproducer once crashed, hung or misbehaved.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <sys/stat.h>

#include "host/anim/animation.h"
#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/image_io.h"
#include "host/scene/gltf_check.h"
#include "tests/support/temp_dir.h"

using namespace zrak;
namespace fs = std::filesystem;

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
}  // namespace

TEST_CASE("untrusted: an animation time that is not a number is refused, never searched for", "[untrusted]") {
  // find_segment once took NaN past every key (upper_bound found none) and read after the array.
  Track<Vec3> track;
  track.times = {0.0, 1.0, 2.0};
  track.values = {Vec3(0.0f), Vec3(1.0f), Vec3(2.0f)};
  track.mode = Interpolation::kLinear;
  CHECK(sample(track, 1.5).x == Approx(1.5f));
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()})
    CHECK_THROWS_WITH(sample(track, bad), Catch::Contains("is not a finite number of seconds"));
  Character c;
  c.clips.push_back(Clip{});
  c.clips.back().duration = 2.0;
  CHECK_THROWS_WITH(c.pose(std::nan("")), Catch::Contains("character animation"));
}

TEST_CASE("untrusted: writes go through symbolic links to their targets", "[untrusted]") {
  test::TempDir dir;
  fs::create_directories(dir.path() / "real");
  std::ofstream(dir.file("real/a.txt")) << "old";
  fs::create_symlink("real/a.txt", dir.path() / "link.txt");
  CHECK(output_target(dir.file("link.txt")) == (dir.path() / "real/a.txt").string());
  write_file_atomic(dir.file("link.txt"), "new", 3);
  CHECK(fs::is_symlink(dir.path() / "link.txt"));
  CHECK(slurp(dir.file("real/a.txt")) == "new");
  // No temporary left beside the target.
  CHECK(std::distance(fs::directory_iterator(dir.path() / "real"), fs::directory_iterator()) == 1);

  fs::create_symlink("b.txt", dir.path() / "c.txt");
  fs::create_symlink("c.txt", dir.path() / "b.txt");
  CHECK_THROWS_WITH(write_file_atomic(dir.file("b.txt"), "x", 1), Catch::Contains("more than 40 symbolic links"));
}

TEST_CASE("untrusted: a device is written in place, and a full one is an error naming it", "[untrusted]") {
  struct stat st {};
  if (::stat("/dev/full", &st) != 0 || !S_ISCHR(st.st_mode)) return;  // no /dev/full here: nothing to check
  CHECK_THROWS_WITH(write_file_atomic("/dev/full", "bytes", 5),
                    Catch::Contains("/dev/full: cannot write (No space left on device)"));
  REQUIRE(::stat("/dev/full", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
  write_file_atomic("/dev/null", "bytes", 5);  // a device that takes them: no error
  REQUIRE(::stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
}

TEST_CASE("untrusted: a read root refuses files outside it, through '..' and links", "[untrusted]") {
  test::TempDir dir;
  fs::create_directories(dir.path() / "root/sub");
  std::ofstream(dir.file("root/sub/in.txt")) << "in";
  std::ofstream(dir.file("out.txt")) << "out";
  fs::create_symlink(dir.path() / "out.txt", dir.path() / "root/escape.txt");
  CHECK(path_within(dir.file("root/sub/in.txt"), dir.file("root")));
  CHECK_FALSE(path_within(dir.file("root/../out.txt"), dir.file("root")));
  CHECK_FALSE(path_within(dir.file("root/escape.txt"), dir.file("root")));
  CHECK_FALSE(path_within(dir.file("rootless.txt"), dir.file("root")));  // a prefix of the name is not inside

  set_read_root(dir.file("root"));
  CHECK(read_file(dir.file("root/sub/in.txt")).size() == 2);
  CHECK_THROWS_WITH(read_file(dir.file("root/sub/../../out.txt")), Catch::Contains("is outside the directory"));
  CHECK_THROWS_WITH(read_file(dir.file("root/escape.txt")), Catch::Contains("is outside the directory"));
  int w = 0, h = 0;
  CHECK_THROWS_WITH(read_image(dir.file("out.txt"), w, h), Catch::Contains("is outside the directory"));
  set_read_root("");
  CHECK(read_file(dir.file("out.txt")).size() == 3);
  CHECK_THROWS_WITH(set_read_root(dir.file("out.txt")), Catch::Contains("not a directory"));
}

TEST_CASE("untrusted: messages quote at most 40 escaped characters of a file", "[untrusted]") {
  CHECK(quote_excerpt("tri") == "'tri'");
  CHECK(quote_excerpt(std::string("a\nb\x01\\", 5)) == "'a\\x0ab\\x01\\x5c'");
  const std::string line = "root:x:0:0:root:/root:/bin/bash" + std::string(1000, 'x');
  const std::string q = quote_excerpt(line);
  CHECK(q == "'" + line.substr(0, 40) + "…'");
}

TEST_CASE("untrusted: glTF references must be data: URIs or files beside the glTF", "[untrusted]") {
  test::TempDir dir;
  const std::string gltf = dir.file("m.gltf");
  std::ofstream(dir.file("m.bin")) << "0123";
  CHECK_NOTHROW(check_gltf_uri(gltf, "buffer", 0, "m.bin"));
  CHECK_NOTHROW(check_gltf_uri(gltf, "buffer", 0, "data:application/octet-stream;base64,AAAA"));
  CHECK_NOTHROW(check_gltf_uri(gltf, "image", 0, "m%2Ebin"));  // percent-encoded "m.bin"
  CHECK_THROWS_WITH(check_gltf_uri(gltf, "buffer", 2, "https://example.com/x.bin"),
                    Catch::Contains("buffer 2's uri 'https://example.com/x.bin' is a URL (https:)"));
  CHECK_THROWS_WITH(check_gltf_uri(gltf, "image", 0, "file:///etc/passwd"), Catch::Contains("is a URL (file:)"));
  CHECK_THROWS_WITH(check_gltf_uri(gltf, "image", 1, "/etc/passwd"), Catch::Contains("is an absolute path"));
  CHECK_THROWS_WITH(check_gltf_uri(gltf, "buffer", 0, "missing.bin"), Catch::Contains("does not exist"));

  std::ofstream(gltf) << R"({"asset":{"version":"2.0"},"buffers":[{"uri":"m.bin","byteLength":4},)"
                      << R"({"uri":"http://x/y.bin","byteLength":4}]})";
  CHECK_THROWS_WITH(check_gltf_references(gltf), Catch::Contains("buffer 1's uri 'http://x/y.bin' is a URL"));
  std::ofstream(gltf) << "not json";  // the importer reports that one
  CHECK_NOTHROW(check_gltf_references(gltf));
}

TEST_CASE("untrusted: a PNG header that claims too many pixels is refused before allocating", "[untrusted]") {
  const std::string hostile = std::string(ZRAK_TEST_DATA_DIR) + "/hostile/";
  int w = 0, h = 0;
  CHECK_THROWS_WITH(read_image(hostile + "huge_header.png", w, h),
                    Catch::Contains("huge_header.png: the image claims 15000x15000 pixels"));
  const std::vector<char> bytes = read_file(hostile + "huge_header.png");
  CHECK_THROWS_WITH(read_image_from_memory("embedded", bytes.data(), bytes.size(), "png", w, h),
                    Catch::Contains("embedded: the image claims 15000x15000 pixels"));
  // A chunk whose length field says 1.9 GB: refused before libpng allocates it.
  CHECK_THROWS_WITH(read_image(std::string(ZRAK_TEST_DATA_DIR) + "/fuzz-regressions/image/libpng-chunk-malloc-1.9GB.png",
                               w, h),
                    Catch::Contains("claims") && Catch::Contains("more than the file has after it"));
  // libpng's own error as zrak's message, nothing printed by the library.
  CHECK_THROWS_WITH(read_image(hostile + "truncated_pixels.png", w, h),
                    Catch::Contains("truncated_pixels.png: cannot read image: "));
}
