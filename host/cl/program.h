// A built OpenCL program, its on-disk binary cache, and typed kernels.
//
//   Program& p = cl.program();                  // zrak.cl, cached
//   Kernel k(p, "intersect_closest");
//   k.set_args(rays, hits, count, nodes, ...);  // ClBuffer<T>s and trivially copyable values
//   k.run(cl, count);
//
// Cache (Cycles/LuxCore style): key = hash of source + build options + platform + device +
// device version + driver version. Entries live in $ZRAK_CACHE_DIR, else
// $XDG_CACHE_HOME/zrak, else ~/.cache/zrak; they are written to a temporary name and renamed.
// A corrupt or stale entry is deleted and rebuilt with one log line. ZRAK_NO_CACHE=1 turns
// the cache off.
#pragma once

#include <CL/cl.h>

#include <string>
#include <type_traits>

#include "host/cl/buffer.h"
#include "host/cl/context.h"
#include "host/cl/error.h"
#include "host/cl/handle.h"

namespace zrak {

// Thrown when the device compiler rejects the source; the message holds the build log.
class KernelBuildError : public Error {
 public:
  using Error::Error;
};

class Program {
 public:
  Program(const ClContext& cl, const std::string& source, const std::string& options);

  cl_program get() const { return program_.get(); }
  double build_ms() const { return build_ms_; }
  bool from_cache() const { return from_cache_; }
  const std::string& cache_path() const { return cache_path_; }  // "" when the cache is off

 private:
  bool try_load_cached(const ClContext& cl, const std::string& options);
  void build_from_source(const ClContext& cl, const std::string& source, const std::string& options);
  void store_cached(const ClContext& cl);

  ClHandle<cl_program> program_;
  std::string cache_path_;
  double build_ms_ = 0.0;
  bool from_cache_ = false;
};

// Where the cache lives for this process ("" when off).
std::string program_cache_dir();

// A __local buffer argument of `bytes` (each work-group gets its own).
struct LocalMemory {
  size_t bytes = 0;
};

class Kernel {
 public:
  Kernel(const Program& program, const char* name);

  // Work items per work-group for this kernel on cl's device: `cpu` on CPU devices (what PoCL
  // runs best, measured), else from the device's own answers for this kernel (its largest
  // work-group and preferred multiple: 128 items, a few warps or wavefronts, where it allows),
  // at most kMaxWorkGroupItems. ZRAK_LOCAL_SIZE=N sets it for every kernel (tests: the GPU
  // path's work-group scan at any group size).
  size_t local_size(const ClContext& cl, size_t cpu) const;

  template <typename... Args>
  void set_args(const Args&... args) {
    cl_uint index = 0;
    (set_arg(index++, args), ...);
  }

  // Enqueues a 1-D range of `global` work items (rounded up to a multiple of the local size;
  // kernels bounds-check their id). Returns the event when `event` is given.
  void run(const ClContext& cl, size_t global, size_t local = 0, cl_event* event = nullptr) const;

  cl_kernel get() const { return kernel_.get(); }
  const std::string& name() const { return name_; }

 private:
  void set_arg(cl_uint index, const LocalMemory& local) { set_raw(index, local.bytes, nullptr); }
  template <typename T>
  void set_arg(cl_uint index, const ClBuffer<T>& buffer) {
    const cl_mem mem = buffer.mem();
    set_raw(index, sizeof mem, &mem);
  }
  template <typename T>
  void set_arg(cl_uint index, const T& value) {
    static_assert(std::is_trivially_copyable<T>::value, "kernel arguments must be trivially copyable");
    static_assert(!std::is_pointer<T>::value, "pass a ClBuffer, not a pointer");
    set_raw(index, sizeof value, &value);
  }
  void set_raw(cl_uint index, size_t size, const void* value);

  ClHandle<cl_kernel> kernel_;
  std::string name_;
};

}  // namespace zrak
