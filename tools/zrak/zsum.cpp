// Pixel-sum slices (zsum.h; the format is docs/zsum-format.md).
#include "tools/zrak/zsum.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <numeric>

#include "host/core/check.h"
#include "host/core/file_io.h"

namespace zrak {
namespace {

constexpr uint32_t kMaxSide = 65536;

bool little_endian() {
  const uint16_t one = 1;
  unsigned char b = 0;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

void put32(unsigned char* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
void put64(unsigned char* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
uint32_t get32(const unsigned char* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
uint64_t get64(const unsigned char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

uint64_t swap64(uint64_t v) {
  uint64_t r = 0;
  for (int i = 0; i < 8; ++i) r = (r << 8) | ((v >> (8 * i)) & 0xff);
  return r;
}

std::string hex64(uint64_t v) {
  char buffer[19];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

// The payload's bytes in the file's order (little-endian int64).
std::vector<int64_t> to_file_order(const std::vector<int64_t>& sums) {
  if (little_endian()) return sums;
  std::vector<int64_t> out(sums.size());
  for (size_t i = 0; i < sums.size(); ++i) out[i] = static_cast<int64_t>(swap64(static_cast<uint64_t>(sums[i])));
  return out;
}

}  // namespace

std::string ZsumHeader::range() const {
  return "samples " + std::to_string(first_sample) + ":" + std::to_string(end_sample) + " of " +
         std::to_string(total_samples);
}

uint64_t fnv1a64(const void* data, size_t bytes, uint64_t h) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

void write_zsum(const std::string& path, ZsumHeader h, const std::vector<int64_t>& sums) {
  ZK_ASSERT(sums.size() == h.pixels() * h.channels, "pixel sums of the header's size");
  const std::vector<int64_t> payload = to_file_order(sums);
  h.payload_hash = fnv1a64(payload.data(), payload.size() * sizeof(int64_t));
  unsigned char head[ZsumHeader::kHeaderBytes] = {};
  std::memcpy(head, ZsumHeader::kMagic, 8);
  put32(head + 8, ZsumHeader::kVersion);
  put32(head + 12, ZsumHeader::kHeaderBytes);
  put32(head + 16, h.width);
  put32(head + 20, h.height);
  put32(head + 24, h.channels);
  put32(head + 28, h.fraction_bits);
  put32(head + 32, h.total_samples);
  put32(head + 36, h.first_sample);
  put32(head + 40, h.end_sample);
  put32(head + 44, h.seed);
  put64(head + 48, h.scene_hash);
  put64(head + 56, h.payload_hash);
  std::memcpy(head + 64, h.device.data(), std::min<size_t>(h.device.size(), ZsumHeader::kDeviceNameBytes - 1));
  write_output(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(head), sizeof head);
    out.write(reinterpret_cast<const char*>(payload.data()), static_cast<std::streamsize>(payload.size() * sizeof(int64_t)));
    out.close();
    if (!out) throw Error(tmp + ": cannot write");
  });
}

namespace {

ZsumHeader read_header(std::ifstream& in, const std::string& path) {
  require_within_read_root(path);
  if (!in) throw InputError(path, "cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  unsigned char head[ZsumHeader::kHeaderBytes] = {};
  if (size < 8 || !in.read(reinterpret_cast<char*>(head), 8) || std::memcmp(head, ZsumHeader::kMagic, 8) != 0)
    throw InputError(path, "not a zrak pixel-sum file (no ZRAKSUMS magic; `zrak render --sums` writes them)");
  if (size < static_cast<std::streamoff>(ZsumHeader::kHeaderBytes) ||
      !in.read(reinterpret_cast<char*>(head + 8), ZsumHeader::kHeaderBytes - 8))
    throw InputError(path, "truncated: " + std::to_string(size) + " bytes, shorter than the 128-byte header");
  const uint32_t version = get32(head + 8), header_bytes = get32(head + 12);
  if (version != ZsumHeader::kVersion)
    throw InputError(path, "format version " + std::to_string(version) + "; this zrak reads version 1");
  if (header_bytes != ZsumHeader::kHeaderBytes)
    throw InputError(path, "header of " + std::to_string(header_bytes) + " bytes; version 1 has 128");
  ZsumHeader h;
  h.width = get32(head + 16);
  h.height = get32(head + 20);
  h.channels = get32(head + 24);
  h.fraction_bits = get32(head + 28);
  h.total_samples = get32(head + 32);
  h.first_sample = get32(head + 36);
  h.end_sample = get32(head + 40);
  h.seed = get32(head + 44);
  h.scene_hash = get64(head + 48);
  h.payload_hash = get64(head + 56);
  const char* name = reinterpret_cast<const char*>(head + 64);
  h.device.assign(name, strnlen(name, ZsumHeader::kDeviceNameBytes));
  if (h.width < 1 || h.height < 1 || h.width > kMaxSide || h.height > kMaxSide)
    throw InputError(path, "image size " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                               ": expected sides 1.." + std::to_string(kMaxSide));
  if (h.channels != 3) throw InputError(path, std::to_string(h.channels) + " channels; expected 3 (RGB)");
  if (h.fraction_bits != 24)
    throw InputError(path, "fixed point with " + std::to_string(h.fraction_bits) + " fraction bits; zrak's has 24");
  if (!(h.first_sample < h.end_sample && h.end_sample <= h.total_samples))
    throw InputError(path, "sample range " + std::to_string(h.first_sample) + ":" + std::to_string(h.end_sample) +
                               " of " + std::to_string(h.total_samples) + ": expected A:B with A < B <= N");
  const uint64_t expected = ZsumHeader::kHeaderBytes + static_cast<uint64_t>(h.pixels()) * h.channels * 8;
  if (static_cast<uint64_t>(size) != expected)
    throw InputError(path, std::string(static_cast<uint64_t>(size) < expected ? "truncated" : "too long") + ": " +
                               std::to_string(size) + " bytes, expected " + std::to_string(expected) + " for " +
                               std::to_string(h.width) + "x" + std::to_string(h.height) + " pixels");
  return h;
}

}  // namespace

ZsumHeader read_zsum_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return read_header(in, path);
}

ZsumHeader read_zsum(const std::string& path, std::vector<int64_t>* sums) {
  std::ifstream in(path, std::ios::binary);
  const ZsumHeader h = read_header(in, path);
  sums->assign(h.pixels() * h.channels, 0);
  if (!in.read(reinterpret_cast<char*>(sums->data()), static_cast<std::streamsize>(sums->size() * sizeof(int64_t))))
    throw InputError(path, "cannot read the pixel sums");
  const uint64_t hash = fnv1a64(sums->data(), sums->size() * sizeof(int64_t));
  if (hash != h.payload_hash)
    throw InputError(path, "corrupt: the pixel sums' hash is " + hex64(hash) + ", the header says " +
                               hex64(h.payload_hash));
  if (!little_endian())
    for (int64_t& v : *sums) v = static_cast<int64_t>(swap64(static_cast<uint64_t>(v)));
  return h;
}

void check_zsum_slices(const std::vector<std::string>& paths, const std::vector<ZsumHeader>& headers) {
  ZK_ASSERT(paths.size() == headers.size() && !paths.empty(), "one path per header");
  const ZsumHeader& a = headers[0];
  for (size_t i = 1; i < headers.size(); ++i) {
    const ZsumHeader& b = headers[i];
    const std::string pair = paths[i] + " and " + paths[0];
    if (b.width != a.width || b.height != a.height)
      throw Error(pair + " are of different sizes (" + std::to_string(b.width) + "x" + std::to_string(b.height) +
                  ", " + std::to_string(a.width) + "x" + std::to_string(a.height) + "): slices of one render share it");
    if (b.scene_hash != a.scene_hash)
      throw Error(pair + " are of different scenes or settings (scene hash " + hex64(b.scene_hash) + ", " +
                  hex64(a.scene_hash) + ")");
    if (b.seed != a.seed)
      throw Error(pair + " have different seeds (" + std::to_string(b.seed) + ", " + std::to_string(a.seed) + ")");
    if (b.total_samples != a.total_samples)
      throw Error(pair + " are slices of renders of different sample counts (" + std::to_string(b.total_samples) +
                  ", " + std::to_string(a.total_samples) + " samples per pixel)");
  }
  std::vector<size_t> order(headers.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t x, size_t y) { return headers[x].first_sample < headers[y].first_sample; });
  const auto span = [&](size_t i) {
    return paths[i] + " (samples " + std::to_string(headers[i].first_sample) + ":" +
           std::to_string(headers[i].end_sample) + ")";
  };
  uint32_t next = 0;  // every sample below it is in a slice
  for (size_t k = 0; k < order.size(); ++k) {
    const ZsumHeader& h = headers[order[k]];
    if (h.first_sample < next)
      throw Error(span(order[k - 1]) + " and " + span(order[k]) + " overlap: each sample must be in one slice");
    if (h.first_sample > next)
      throw Error("samples " + std::to_string(next) + ":" + std::to_string(h.first_sample) + " of " +
                  std::to_string(a.total_samples) + " are in no slice (the next is " + span(order[k]) + ")");
    next = h.end_sample;
  }
  if (next != a.total_samples)
    throw Error("samples " + std::to_string(next) + ":" + std::to_string(a.total_samples) + " of " +
                std::to_string(a.total_samples) + " are in no slice (the last is " + span(order.back()) + ")");
}

}  // namespace zrak
