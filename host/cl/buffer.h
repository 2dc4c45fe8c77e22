// A typed device buffer: ClBuffer<T> holds `size()` elements of a trivially copyable T.
#pragma once

#include <CL/cl.h>

#include <algorithm>
#include <string>
#include <type_traits>
#include <vector>

#include "host/cl/context.h"
#include "host/cl/error.h"
#include "host/cl/handle.h"

namespace zrak {

template <typename T>
class ClBuffer {
  static_assert(std::is_trivially_copyable<T>::value, "device buffers hold trivially copyable types");

 public:
  ClBuffer() = default;
  ClBuffer(const ClContext& cl, size_t count, cl_mem_flags flags = CL_MEM_READ_WRITE) {
    allocate(cl, count, flags);
  }

  // Grows (never shrinks) the allocation to hold `count` elements; contents are undefined.
  void reserve(const ClContext& cl, size_t count, cl_mem_flags flags = CL_MEM_READ_WRITE) {
    if (!mem_ || count > capacity_) allocate(cl, count, flags);
    size_ = count;
  }

  void upload(const ClContext& cl, const T* data, size_t count) {
    reserve(cl, count);
    if (count > 0)
      ZK_CL_CHECK(clEnqueueWriteBuffer(cl.queue(), mem_.get(), CL_TRUE, 0, count * sizeof(T), data,
                                       0, nullptr, nullptr));
  }
  void upload(const ClContext& cl, const std::vector<T>& data) { upload(cl, data.data(), data.size()); }
  // Reserves `count` elements and lets write(T*) fill all of them in place, through a map
  // (CL_MAP_WRITE_INVALIDATE_REGION): on a CPU device that is the buffer's own memory, so a
  // big array is made once, where it lives, instead of being built on the host and copied.
  template <typename Write>
  void write_mapped(const ClContext& cl, size_t count, Write&& write) {
    reserve(cl, count);
    if (count == 0) return;
    cl_int err = CL_SUCCESS;
    void* p = clEnqueueMapBuffer(cl.queue(), mem_.get(), CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0,
                                 count * sizeof(T), 0, nullptr, nullptr, &err);
    if (err != CL_SUCCESS) throw ClError(err, "clEnqueueMapBuffer of " + std::to_string(count * sizeof(T)) + " bytes");
    auto unmap = [&] {
      ZK_CL_CHECK(clEnqueueUnmapMemObject(cl.queue(), mem_.get(), p, 0, nullptr, nullptr));
      ZK_CL_CHECK(clFinish(cl.queue()));
    };
    try {
      write(static_cast<T*>(p));
    } catch (...) {
      clEnqueueUnmapMemObject(cl.queue(), mem_.get(), p, 0, nullptr, nullptr);
      clFinish(cl.queue());
      throw;
    }
    unmap();
  }

  // Writes `count` elements at element `offset` (blocking); the buffer must hold them already.
  void write_range(const ClContext& cl, size_t offset, const T* data, size_t count) {
    ZK_ASSERT(offset + count <= size_, "a write past the end of a buffer");
    if (count > 0)
      ZK_CL_CHECK(clEnqueueWriteBuffer(cl.queue(), mem_.get(), CL_TRUE, offset * sizeof(T), count * sizeof(T), data,
                                       0, nullptr, nullptr));
  }

  // Grows the buffer to `count` elements keeping the first size() where they are (a device-side
  // copy into a new allocation of at least 1.5× the old capacity when it must move); the
  // elements past the old size are undefined.
  void grow_preserving(const ClContext& cl, size_t count, cl_mem_flags flags = CL_MEM_READ_WRITE) {
    if (!mem_) return reserve(cl, count, flags);
    if (count <= capacity_) {
      size_ = std::max(size_, count);
      return;
    }
    ClBuffer<T> bigger;
    bigger.allocate(cl, std::max(count, capacity_ + capacity_ / 2), flags);
    if (size_ > 0)
      ZK_CL_CHECK(clEnqueueCopyBuffer(cl.queue(), mem_.get(), bigger.mem_.get(), 0, 0, size_ * sizeof(T), 0, nullptr,
                                      nullptr));
    ZK_CL_CHECK(clFinish(cl.queue()));
    mem_ = std::move(bigger.mem_);
    capacity_ = bigger.capacity_;
    size_ = count;
  }

  void download(const ClContext& cl, T* out, size_t count) const {
    ZK_ASSERT(count <= size_, "download past the end of a buffer");
    if (count > 0)
      ZK_CL_CHECK(clEnqueueReadBuffer(cl.queue(), mem_.get(), CL_TRUE, 0, count * sizeof(T), out, 0,
                                      nullptr, nullptr));
  }
  std::vector<T> download(const ClContext& cl) const {
    std::vector<T> out(size_);
    download(cl, out.data(), size_);
    return out;
  }

  cl_mem mem() const { return mem_.get(); }
  size_t size() const { return size_; }
  size_t bytes() const { return size_ * sizeof(T); }

 private:
  void allocate(const ClContext& cl, size_t count, cl_mem_flags flags) {
    // OpenCL forbids empty buffers; one element stands in for none.
    const size_t bytes = (count > 0 ? count : 1) * sizeof(T);
    if (bytes > cl.device().max_alloc_bytes)
      throw DeviceMemoryError("a device buffer of " + std::to_string(bytes) + " bytes exceeds the device's " +
                  "maximum allocation of " + std::to_string(cl.device().max_alloc_bytes) +
                  " bytes (" + cl.device().name + ")");
    cl_int err = CL_SUCCESS;
    cl_mem m = clCreateBuffer(cl.context(), flags, bytes, nullptr, &err);
    if (err != CL_SUCCESS)
      throw ClError(err, "clCreateBuffer of " + std::to_string(bytes) + " bytes on " + cl.device().name);
    mem_.reset(m);
    capacity_ = count > 0 ? count : 1;
    size_ = count;
  }

  ClHandle<cl_mem> mem_;
  size_t size_ = 0;
  size_t capacity_ = 0;
};

}  // namespace zrak
