#include "host/cl/program.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include <unistd.h>

#include "host/cl/kernel_source.h"
#include "host/core/log.h"
#include "host/core/timing.h"

namespace zrak {
namespace fs = std::filesystem;
namespace {

constexpr char kMagic[8] = {'Z', 'R', 'A', 'K', 'P', 'R', 'G', '1'};

uint64_t fnv1a(const void* data, size_t n, uint64_t h) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

// 128 bits from two FNV-1a streams with different bases: enough to make collisions between
// cache keys a non-issue (this is a cache key, not a security boundary).
struct Key {
  uint64_t a = 0xcbf29ce484222325ull, b = 0x84222325cbf29ce4ull;
  void add(const std::string& s) {
    const uint64_t n = s.size();
    a = fnv1a(&n, sizeof n, a);
    b = fnv1a(&n, sizeof n, b ^ 0x9e3779b97f4a7c15ull);
    a = fnv1a(s.data(), s.size(), a);
    b = fnv1a(s.data(), s.size(), b);
  }
  std::string hex() const {
    char buf[33];
    std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(a),
                  static_cast<unsigned long long>(b));
    return buf;
  }
};

std::string build_log(cl_program program, cl_device_id device) {
  size_t n = 0;
  clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &n);
  std::string log(n, '\0');
  if (n > 0) clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, n, log.data(), nullptr);
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

// Cache entry: magic, payload size (u64), payload hash (u64), payload (the device binary).
bool read_entry(const std::string& path, std::vector<unsigned char>& payload) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char magic[8];
  uint64_t size = 0, hash = 0;
  in.read(magic, 8);
  in.read(reinterpret_cast<char*>(&size), 8);
  in.read(reinterpret_cast<char*>(&hash), 8);
  if (!in || std::memcmp(magic, kMagic, 8) != 0 || size == 0 || size > (1ull << 31)) return false;
  payload.resize(size);
  in.read(reinterpret_cast<char*>(payload.data()), static_cast<std::streamsize>(size));
  if (!in || in.peek() != std::char_traits<char>::eof()) return false;
  return fnv1a(payload.data(), payload.size(), 0xcbf29ce484222325ull) == hash;
}

}  // namespace

// Defined here, not in kernel_source.cpp: that file is also built into the zrak_embed tool,
// which has no embedded source to return.
std::string kernel_program_source() {
  if (const char* dir = std::getenv("ZRAK_KERNEL_DIR"); dir != nullptr && *dir != '\0')
    return expand_kernel_source(dir, "zrak.cl");
  return embedded_kernel_source();
}

std::string kernel_build_options(const DeviceInfo& device, int packet_width, int kd_stack) {
  // No fast-math: traversal relies on IEEE infinities and NaNs for axis-parallel rays.
  std::string options = "-cl-std=CL1.2 -DZK_PACKET_WIDTH=" + std::to_string(packet_width);
  if (kd_stack > 0) options += " -DZK_KD_STACK=" + std::to_string(kd_stack);
  // OpenCL lets float division be off by 2.5 ulp; where the device can divide exactly, ask
  // for it, so that it computes what the host reference computes.
  if (device.correctly_rounded_divide) options += " -cl-fp32-correctly-rounded-divide-sqrt";
  // The pixel sums' atomics: 64-bit where the device has them, else 32-bit pairs.
  options += device.use_int64_atomics() ? " -DZK_INT64_ATOMICS=1" : " -DZK_INT64_ATOMICS=0";
  // Oclgrind 21.10 (a simulator, useful beside PoCL as a device of another kind) cannot run
  // what its own compiler optimises: "Undefined external function:
  // llvm.experimental.noalias.scope.decl" when the kernels are created.
  if (device.is_simulator()) options += " -cl-opt-disable";
  return options;
}

std::string program_cache_dir() {
  const char* off = std::getenv("ZRAK_NO_CACHE");
  if (off != nullptr && *off != '\0' && std::strcmp(off, "0") != 0) return "";
  if (const char* d = std::getenv("ZRAK_CACHE_DIR"); d != nullptr && *d != '\0') return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x != nullptr && *x != '\0')
    return std::string(x) + "/zrak";
  if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') return std::string(h) + "/.cache/zrak";
  return "";
}

Program::Program(const ClContext& cl, const std::string& source, const std::string& options) {
  // Not for a simulator: Oclgrind builds with options of its own (OCLGRIND_BUILD_OPTIONS)
  // that the key cannot see, and reading its programs back saves nothing.
  const std::string dir = cl.device().is_simulator() ? std::string() : program_cache_dir();
  if (!dir.empty()) {
    const DeviceInfo& d = cl.device();
    Key key;
    for (const std::string* s : {&source, &options, &d.platform_name, &d.platform_version, &d.name,
                                 &d.version, &d.driver_version})
      key.add(*s);
    cache_path_ = dir + "/" + key.hex() + ".clbin";
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (!cache_path_.empty() && try_load_cached(cl, options)) {
    from_cache_ = true;
  } else {
    build_from_source(cl, source, options);
    if (!cache_path_.empty()) store_cached(cl);
  }
  build_ms_ = ms_since(t0);
  log_debug("program " + std::string(from_cache_ ? "loaded from cache" : "built from source") + " in " +
            std::to_string(build_ms_) + " ms");
}

bool Program::try_load_cached(const ClContext& cl, const std::string& options) {
  std::error_code ec;
  if (!fs::exists(cache_path_, ec)) return false;
  std::vector<unsigned char> binary;
  if (read_entry(cache_path_, binary)) {
    const unsigned char* ptr = binary.data();
    const size_t size = binary.size();
    cl_int status = CL_SUCCESS, err = CL_SUCCESS;
    cl_device_id device = cl.device().device;
    ClHandle<cl_program> p(clCreateProgramWithBinary(cl.context(), 1, &device, &size, &ptr, &status, &err));
    if (err == CL_SUCCESS && status == CL_SUCCESS &&
        clBuildProgram(p.get(), 1, &device, options.c_str(), nullptr, nullptr) == CL_SUCCESS) {
      program_ = std::move(p);
      return true;
    }
  }
  log_info("program cache: entry " + cache_path_ + " is corrupt or stale; deleting it and rebuilding");
  fs::remove(cache_path_, ec);
  return false;
}

void Program::build_from_source(const ClContext& cl, const std::string& source, const std::string& options) {
  const char* text = source.c_str();
  const size_t length = source.size();
  cl_int err = CL_SUCCESS;
  program_.reset(clCreateProgramWithSource(cl.context(), 1, &text, &length, &err));
  if (err != CL_SUCCESS) throw ClError(err, "clCreateProgramWithSource");
  cl_device_id device = cl.device().device;
  err = clBuildProgram(program_.get(), 1, &device, options.c_str(), nullptr, nullptr);
  if (err != CL_SUCCESS)
    throw KernelBuildError("building zrak's OpenCL kernels failed on " + cl.device().name + " (" +
                           cl_error_name(err) + "); build log:\n" + build_log(program_.get(), device));
}

void Program::store_cached(const ClContext& cl) {
  size_t size = 0;
  if (clGetProgramInfo(program_.get(), CL_PROGRAM_BINARY_SIZES, sizeof size, &size, nullptr) != CL_SUCCESS ||
      size == 0)
    return;  // a driver without binaries: nothing to cache
  std::vector<unsigned char> binary(size);
  unsigned char* ptr = binary.data();
  if (clGetProgramInfo(program_.get(), CL_PROGRAM_BINARIES, sizeof ptr, &ptr, nullptr) != CL_SUCCESS) return;

  std::error_code ec;
  const fs::path final_path(cache_path_);
  fs::create_directories(final_path.parent_path(), ec);
  std::random_device rd;
  const std::string tmp = cache_path_ + ".tmp." + std::to_string(getpid()) + "." + std::to_string(rd());
  {
    std::ofstream out(tmp, std::ios::binary);
    const uint64_t n = size, hash = fnv1a(binary.data(), binary.size(), 0xcbf29ce484222325ull);
    out.write(kMagic, 8);
    out.write(reinterpret_cast<const char*>(&n), 8);
    out.write(reinterpret_cast<const char*>(&hash), 8);
    out.write(reinterpret_cast<const char*>(binary.data()), static_cast<std::streamsize>(size));
    out.close();
    if (!out) {
      log_debug("program cache: cannot write " + tmp + "; continuing without caching");
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, final_path, ec);  // atomic: readers see the old entry or the whole new one
  if (ec) fs::remove(tmp, ec);
}

Kernel::Kernel(const Program& program, const char* name) : name_(name) {
  cl_int err = CL_SUCCESS;
  kernel_.reset(clCreateKernel(program.get(), name, &err));
  if (err != CL_SUCCESS) throw ClError(err, std::string("clCreateKernel(\"") + name + "\")");
}

size_t Kernel::local_size(const ClContext& cl, size_t cpu) const {
  if (const char* env = std::getenv("ZRAK_LOCAL_SIZE"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    const unsigned long n = std::strtoul(env, &end, 10);
    if (*end != '\0' || n < 1 || n > kMaxWorkGroupItems)
      throw Error(std::string("ZRAK_LOCAL_SIZE='") + env + "': expected work items per group, 1 to " +
                  std::to_string(kMaxWorkGroupItems));
    return n;
  }
  const DeviceInfo& d = cl.device();
  size_t most = 0, multiple = 1;
  ZK_CL_CHECK(clGetKernelWorkGroupInfo(kernel_.get(), d.device, CL_KERNEL_WORK_GROUP_SIZE, sizeof most, &most, nullptr));
  ZK_CL_CHECK(clGetKernelWorkGroupInfo(kernel_.get(), d.device, CL_KERNEL_PREFERRED_WORK_GROUP_SIZE_MULTIPLE,
                                       sizeof multiple, &multiple, nullptr));
  most = std::min(most, kMaxWorkGroupItems);
  if ((d.type & CL_DEVICE_TYPE_CPU) && !(d.type & CL_DEVICE_TYPE_GPU)) return std::max<size_t>(1, std::min(cpu, most));
  multiple = std::max<size_t>(1, multiple);
  size_t local = std::min<size_t>(most, std::max<size_t>(multiple, 128 / multiple * multiple));
  if (local > multiple) local = local / multiple * multiple;
  return std::max<size_t>(1, local);
}

void Kernel::set_raw(cl_uint index, size_t size, const void* value) {
  const cl_int err = clSetKernelArg(kernel_.get(), index, size, value);
  if (err != CL_SUCCESS)
    throw ClError(err, "clSetKernelArg(" + name_ + ", argument " + std::to_string(index) + ")");
}

void Kernel::run(const ClContext& cl, size_t global, size_t local, cl_event* event) const {
  if (global == 0) return;
  size_t g = global;
  if (local > 0) g = (global + local - 1) / local * local;
  const cl_int err = clEnqueueNDRangeKernel(cl.queue(), kernel_.get(), 1, nullptr, &g,
                                            local > 0 ? &local : nullptr, 0, nullptr, event);
  if (err != CL_SUCCESS)
    throw ClError(err, "clEnqueueNDRangeKernel(" + name_ + ", " + std::to_string(g) + " items)");
}

}  // namespace zrak
