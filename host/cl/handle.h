// Move-only RAII owners of OpenCL objects; destructors release and never throw.
#pragma once

#include <CL/cl.h>

#include <utility>

namespace zrak {

template <typename T>
struct ClRelease;
template <>
struct ClRelease<cl_context> {
  static void release(cl_context h) { clReleaseContext(h); }
};
template <>
struct ClRelease<cl_command_queue> {
  static void release(cl_command_queue h) { clReleaseCommandQueue(h); }
};
template <>
struct ClRelease<cl_mem> {
  static void release(cl_mem h) { clReleaseMemObject(h); }
};
template <>
struct ClRelease<cl_program> {
  static void release(cl_program h) { clReleaseProgram(h); }
};
template <>
struct ClRelease<cl_kernel> {
  static void release(cl_kernel h) { clReleaseKernel(h); }
};
template <>
struct ClRelease<cl_event> {
  static void release(cl_event h) { clReleaseEvent(h); }
};

template <typename T>
class ClHandle {
 public:
  ClHandle() = default;
  explicit ClHandle(T h) : h_(h) {}
  ~ClHandle() { reset(); }
  ClHandle(const ClHandle&) = delete;
  ClHandle& operator=(const ClHandle&) = delete;
  ClHandle(ClHandle&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  ClHandle& operator=(ClHandle&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }
  void reset(T h = nullptr) {
    if (h_ != nullptr) ClRelease<T>::release(h_);
    h_ = h;
  }
  T get() const { return h_; }
  T* out() {
    reset();
    return &h_;
  }
  explicit operator bool() const { return h_ != nullptr; }

 private:
  T h_ = nullptr;
};

}  // namespace zrak
