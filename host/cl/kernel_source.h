// zrak's OpenCL C source as one string: kernels/zrak.cl with its `#include "…"` lines
// expanded (paths relative to kernels/, each file once) and `#line` markers kept, so the
// device's build log names the real file and line. The same expansion runs at build time
// (tools/cmake/embed_kernels.cpp embeds the result) and at run time under ZRAK_KERNEL_DIR.
#pragma once

#include <string>

namespace zrak {

// Expands `entry` (relative to `kernel_dir`). Throws zrak::Error on a missing include.
std::string expand_kernel_source(const std::string& kernel_dir, const std::string& entry);

// The expanded source embedded at build time.
const char* embedded_kernel_source();

// The program source to build: ZRAK_KERNEL_DIR/zrak.cl expanded from disk when that variable
// is set (edit kernels without rebuilding zrak), the embedded source otherwise.
std::string kernel_program_source();

struct DeviceInfo;

// The options of zrak's program on `device` for a traversal packet width (1, 8 or 16) and a
// kd-tree stack of kd_stack entries (0: the default, ZK_KD_MAX_DEPTH + 1).
std::string kernel_build_options(const DeviceInfo& device, int packet_width, int kd_stack = 0);

}  // namespace zrak
