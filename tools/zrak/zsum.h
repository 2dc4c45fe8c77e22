// Pixel-sum slices (.zsum, docs/zsum-format.md): one slice of a render's samples as the
// renderer's raw fixed-point pixel sums, which `zrak merge` adds into the image that one
// process rendering every sample gives, bit for bit. A library of its own (core only), so
// that the host tests read and write the format without a device.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace zrak {

struct ZsumHeader {
  static constexpr char kMagic[8] = {'Z', 'R', 'A', 'K', 'S', 'U', 'M', 'S'};
  static constexpr uint32_t kVersion = 1;
  static constexpr uint32_t kHeaderBytes = 128;
  static constexpr uint32_t kDeviceNameBytes = 64;

  uint32_t width = 0, height = 0;
  uint32_t channels = 3;       // R, G, B
  uint32_t fraction_bits = 24; // fixed point: 2^fraction_bits per unit (ZK_FIXED_ONE)
  uint32_t total_samples = 0;  // samples per pixel of the whole render (N)
  uint32_t first_sample = 0;   // this slice: samples [first_sample, end_sample) of the N
  uint32_t end_sample = 0;
  uint32_t seed = 0;
  uint64_t scene_hash = 0;     // of the scene and every setting that changes the image (but N, seed)
  uint64_t payload_hash = 0;   // FNV-1a 64 of the payload's bytes (written by write_zsum)
  std::string device;          // the device that rendered it (at most 63 bytes kept)

  size_t pixels() const { return static_cast<size_t>(width) * height; }
  // "samples 64:128 of 256"
  std::string range() const;
};

// FNV-1a, 64 bits, continuing from `h` (the offset basis by default).
uint64_t fnv1a64(const void* data, size_t bytes, uint64_t h = 0xcbf29ce484222325ull);

// Writes the header and `sums` (3 per pixel, rows top to bottom) to `path` by write_output
// (temporary file, then rename). The header's payload_hash is computed here.
void write_zsum(const std::string& path, ZsumHeader header, const std::vector<int64_t>& sums);

// Reads and checks a header: magic, version, sizes, sample range, and that the file is as long
// as the header says. Throws InputError(path, what is wrong).
ZsumHeader read_zsum_header(const std::string& path);

// The header and the sums; also checks the payload's hash.
ZsumHeader read_zsum(const std::string& path, std::vector<int64_t>* sums);

// `zrak merge`'s checks on a set of slices' headers (paths[i] is headers[i]'s file): the
// same scene, size, seed and total sample count, and sample ranges that cover 0 … N once,
// without overlap or gap. Throws Error with one line naming the files and what differs.
void check_zsum_slices(const std::vector<std::string>& paths, const std::vector<ZsumHeader>& headers);

}  // namespace zrak
