#include "tools/zrak/ray_file.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/math.h"

namespace zrak::cli {

namespace {

// Checks rays[0 … n-1], which are rays first … first + n - 1 of the file.
void check_rays(const std::string& path, const DevRay* rays, size_t n, size_t first) {
  for (size_t j = 0; j < n; ++j) {
    const DevRay& r = rays[j];
    const size_t i = first + j;
    const float v[8] = {r.org_tmin.x, r.org_tmin.y, r.org_tmin.z, r.org_tmin.w,
                        r.dir_tmax.x, r.dir_tmax.y, r.dir_tmax.z, r.dir_tmax.w};
    for (int k = 0; k < 8; ++k) {
      // tmax may be +infinity; everything else must be a finite number.
      const bool ok = k == 7 ? !std::isnan(v[k]) : std::isfinite(v[k]);
      if (!ok) {
        static const char* names[8] = {"ox", "oy", "oz", "tmin", "dx", "dy", "dz", "tmax"};
        throw InputError(path, "ray " + std::to_string(i) + ": " + names[k] + " is " + std::to_string(v[k]) +
                                   " (expected a finite number" + (k == 7 ? " or +inf" : "") + ")");
      }
    }
    if (v[4] == 0.0f && v[5] == 0.0f && v[6] == 0.0f)
      throw InputError(path, "ray " + std::to_string(i) + ": direction is (0, 0, 0)");
    if (v[3] < 0.0f)
      throw InputError(path, "ray " + std::to_string(i) + ": tmin is " + std::to_string(v[3]) +
                                 " (expected tmin >= 0: hits behind the origin are not searched)");
    if (v[7] == -kInfinity) throw InputError(path, "ray " + std::to_string(i) + ": tmax is -inf");
  }
}

std::string size_error(size_t size) {
  return "size " + std::to_string(size) +
         " bytes is not a multiple of 32 (8 float32 per ray: ox oy oz tmin dx dy dz tmax)";
}

std::string too_many_rays() {
  return "more than " + std::to_string(kMaxRays) + " rays (" + std::to_string(kMaxRays * sizeof(DevRay) >> 30) +
         " GiB): trace them in several files";
}

}  // namespace

std::vector<DevRay> parse_rays(const std::string& path, const char* data, size_t size) {
  static_assert(sizeof(DevRay) == 32, "RAYS.bin records are 8 float32");
  if (size % sizeof(DevRay) != 0) throw InputError(path, size_error(size));
  if (size / sizeof(DevRay) > kMaxRays) throw InputError(path, too_many_rays());
  std::vector<DevRay> rays(size / sizeof(DevRay));
  if (!rays.empty()) std::memcpy(rays.data(), data, size);
  check_rays(path, rays.data(), rays.size(), 0);
  return rays;
}

std::vector<DevRay> read_rays(const std::string& path) {
  // Read a chunk at a time and check as it comes: a device or pipe (/dev/zero) has no size,
  // and its first bad ray or the ray limit ends the read, not the memory.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not a file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } closer{fd};
  constexpr size_t kChunk = size_t(1) << 20;
  std::vector<DevRay> rays;
  std::vector<char> buffer(kChunk);
  size_t held = 0, total = 0;  // bytes in the buffer not yet made rays; bytes read
  for (;;) {
    const ssize_t n = ::read(fd, buffer.data() + held, buffer.size() - held);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, std::string("cannot read file (") + std::strerror(errno) + ")");
    if (n == 0) break;
    held += static_cast<size_t>(n);
    total += static_cast<size_t>(n);
    const size_t whole = held / sizeof(DevRay);
    if (rays.size() + whole > kMaxRays) throw InputError(path, too_many_rays());
    const size_t first = rays.size();
    rays.resize(first + whole);
    // Fewer than 32 bytes so far: no ray yet, and rays.data() may be null (memcpy's UB even
    // for 0 bytes; make test-sanitize's UBSan on "trace: rays file of the wrong size").
    if (whole != 0) std::memcpy(rays.data() + first, buffer.data(), whole * sizeof(DevRay));
    check_rays(path, rays.data() + first, whole, first);
    held -= whole * sizeof(DevRay);
    std::memmove(buffer.data(), buffer.data() + whole * sizeof(DevRay), held);
  }
  if (held != 0) throw InputError(path, size_error(total));
  return rays;
}

}  // namespace zrak::cli
