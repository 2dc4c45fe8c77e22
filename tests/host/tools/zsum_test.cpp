// The .zsum format (tools/zrak/zsum.h) against docs/zsum-format.md: the bytes at the offsets
// the document gives, a round trip, and merge's checks on sets of headers.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "host/core/check.h"
#include "tools/zrak/zsum.h"

using namespace zrak;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("zrak_zsum_test_" + name)).string();
}

std::vector<unsigned char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), {});
}

uint64_t le(const std::vector<unsigned char>& b, size_t at, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | b[at + i];
  return v;
}

ZsumHeader header(uint32_t first, uint32_t end, uint32_t total = 8) {
  ZsumHeader h;
  h.width = 3;
  h.height = 2;
  h.total_samples = total;
  h.first_sample = first;
  h.end_sample = end;
  h.seed = 7;
  h.scene_hash = 0x0123456789abcdefull;
  return h;
}

std::string message_of(const std::vector<ZsumHeader>& hs) {
  std::vector<std::string> paths;
  for (size_t i = 0; i < hs.size(); ++i) paths.push_back("s" + std::to_string(i));
  try {
    check_zsum_slices(paths, hs);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("zsum: the header's fields at docs/zsum-format.md's offsets, the payload after it, a round trip", "[zsum]") {
  ZsumHeader h = header(2, 5);
  h.device = "a device";
  std::vector<int64_t> sums(18);
  for (size_t i = 0; i < sums.size(); ++i) sums[i] = (int64_t(1) << 40) * int64_t(i) - 3;  // negative first
  const std::string path = temp_path("roundtrip.zsum");
  write_zsum(path, h, sums);
  const std::vector<unsigned char> b = file_bytes(path);
  REQUIRE(b.size() == 128 + 18 * 8);
  CHECK(std::string(b.begin(), b.begin() + 8) == "ZRAKSUMS");
  CHECK(le(b, 8, 4) == 1);
  CHECK(le(b, 12, 4) == 128);
  CHECK(le(b, 16, 4) == 3);
  CHECK(le(b, 20, 4) == 2);
  CHECK(le(b, 24, 4) == 3);
  CHECK(le(b, 28, 4) == 24);
  CHECK(le(b, 32, 4) == 8);
  CHECK(le(b, 36, 4) == 2);
  CHECK(le(b, 40, 4) == 5);
  CHECK(le(b, 44, 4) == 7);
  CHECK(le(b, 48, 8) == 0x0123456789abcdefull);
  CHECK(le(b, 56, 8) == fnv1a64(b.data() + 128, 18 * 8));
  CHECK(std::string(reinterpret_cast<const char*>(b.data() + 64)) == "a device");
  for (size_t i = 0; i < sums.size(); ++i) CHECK(static_cast<int64_t>(le(b, 128 + 8 * i, 8)) == sums[i]);
  // FNV-1a 64's published test vector: "a".
  CHECK(fnv1a64("a", 1) == 0xaf63dc4c8601ec8cull);

  std::vector<int64_t> back;
  const ZsumHeader r = read_zsum(path, &back);
  CHECK(back == sums);
  CHECK(r.width == 3);
  CHECK(r.height == 2);
  CHECK(r.range() == "samples 2:5 of 8");
  CHECK(r.seed == 7);
  CHECK(r.scene_hash == h.scene_hash);
  CHECK(r.device == "a device");
  std::remove(path.c_str());
}

TEST_CASE("zsum: a bad file is one error naming it and what is wrong", "[zsum]") {
  const std::string path = temp_path("bad.zsum");
  write_zsum(path, header(0, 8), std::vector<int64_t>(18, 5));
  std::vector<unsigned char> good = file_bytes(path);
  auto expect = [&](std::vector<unsigned char> bytes, const std::string& what) {
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    std::vector<int64_t> sums;
    CHECK_THROWS_WITH(read_zsum(path, &sums), Catch::Contains(path + ": " + what));
  };
  std::vector<unsigned char> b = good;
  b[0] = 'X';
  expect(b, "not a zrak pixel-sum file");
  expect(std::vector<unsigned char>(good.begin(), good.begin() + 100), "truncated: 100 bytes, shorter than the 128-byte header");
  expect(std::vector<unsigned char>(good.begin(), good.end() - 1), "truncated: 271 bytes, expected 272 for 3x2 pixels");
  b = good;
  b.push_back(0);
  expect(b, "too long: 273 bytes, expected 272");
  b = good;
  b[8] = 2;
  expect(b, "format version 2; this zrak reads version 1");
  b = good;
  b[36] = 9;  // first sample 9 of 8
  expect(b, "sample range 9:8 of 8: expected A:B with A < B <= N");
  b = good;
  b[28] = 16;
  expect(b, "fixed point with 16 fraction bits; zrak's has 24");
  b = good;
  b[200] ^= 1;
  expect(b, "corrupt: the pixel sums' hash is");
  std::remove(path.c_str());
}

TEST_CASE("zsum: merge takes slices that cover every sample once, in any order, and refuses the rest", "[zsum]") {
  CHECK(message_of({header(4, 8), header(0, 1), header(1, 4)}).empty());
  CHECK(message_of({header(0, 8)}).empty());
  CHECK(message_of({header(0, 4), header(3, 8)}) == "s0 (samples 0:4) and s1 (samples 3:8) overlap: each sample must be in one slice");
  CHECK(message_of({header(0, 4), header(0, 4), header(4, 8)}) ==
        "s0 (samples 0:4) and s1 (samples 0:4) overlap: each sample must be in one slice");
  CHECK(message_of({header(0, 3), header(5, 8)}) == "samples 3:5 of 8 are in no slice (the next is s1 (samples 5:8))");
  CHECK(message_of({header(2, 8)}) == "samples 0:2 of 8 are in no slice (the next is s0 (samples 2:8))");
  CHECK(message_of({header(0, 2), header(2, 6)}) == "samples 6:8 of 8 are in no slice (the last is s1 (samples 2:6))");
  ZsumHeader other = header(4, 8);
  other.scene_hash ^= 1;
  CHECK(message_of({header(0, 4), other}) ==
        "s1 and s0 are of different scenes or settings (scene hash 0123456789abcdee, 0123456789abcdef)");
  other = header(4, 8);
  other.seed = 8;
  CHECK(message_of({header(0, 4), other}) == "s1 and s0 have different seeds (8, 7)");
  other = header(4, 8);
  other.height = 3;
  CHECK(message_of({header(0, 4), other}) ==
        "s1 and s0 are of different sizes (3x3, 3x2): slices of one render share it");
  CHECK(message_of({header(0, 4, 8), header(4, 8, 16)}) ==
        "s1 and s0 are slices of renders of different sample counts (16, 8 samples per pixel)");
}
