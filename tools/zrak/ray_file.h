// `zrak trace`'s RAYS.bin (README, "zrak trace file formats"): 8 float32 per ray, read and
// checked. A library of its own (zrak_ray_file) so that tests/fuzz can call it without a device.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "kernels/shared/zrak_shared.h"

namespace zrak::cli {

// At most this many rays in one file (8 GiB): a larger RAYS.bin, or an endless stream such
// as a pipe, ends with an InputError instead of taking all the memory.
constexpr size_t kMaxRays = size_t(1) << 28;

// The rays in `size` bytes at `data`; `name` labels the InputErrors (size not a multiple of
// 32, a NaN or infinite component, a zero direction, tmin < 0, tmax = -inf).
std::vector<DevRay> parse_rays(const std::string& name, const char* data, size_t size);

// The same checks on a file (or a device or pipe), read a chunk at a time and checked as
// it comes: the first bad ray or the ray limit ends the read.
std::vector<DevRay> read_rays(const std::string& path);

}  // namespace zrak::cli
