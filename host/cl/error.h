// OpenCL errors as exceptions: the CL error name, the call that failed and where.
#pragma once

#include <CL/cl.h>

#include <string>

#include "host/core/check.h"

namespace zrak {

// "CL_OUT_OF_RESOURCES" for -5; "CL_ERROR(-1234)" for a code this file does not know.
std::string cl_error_name(cl_int code);

class ClError : public Error {
 public:
  ClError(cl_int code, const char* call, const char* file, int line);
  ClError(cl_int code, const std::string& message);
  cl_int code() const { return code_; }

 private:
  cl_int code_;
};

// A buffer larger than the device allows (its largest allocation, or ZRAK_DEVICE_MEMORY).
class DeviceMemoryError : public Error {
 public:
  using Error::Error;
};

}  // namespace zrak

// The one shape of OpenCL error check (STYLE.md): evaluates `call` once.
#define ZK_CL_CHECK(call)                                                   \
  do {                                                                      \
    const cl_int zk_cl_err_ = (call);                                       \
    if (zk_cl_err_ != CL_SUCCESS)                                           \
      throw ::zrak::ClError(zk_cl_err_, #call, __FILE__, __LINE__);         \
  } while (0)
