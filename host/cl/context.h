// OpenCL platforms and devices: enumeration, choice (--device / ZRAK_DEVICE), and the
// context + in-order profiling queue everything else runs on.
#pragma once

#include <CL/cl.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "host/cl/handle.h"

namespace zrak {

// Work items per work-group zrak launches at most (shade_surface's local scan is sized for it).
constexpr size_t kMaxWorkGroupItems = 256;

struct DeviceInfo {
  int index = -1;  // position in list_devices(), over all platforms
  cl_platform_id platform = nullptr;
  cl_device_id device = nullptr;
  std::string platform_name, platform_version;
  std::string name, vendor, version, driver_version, c_version;
  cl_device_type type = 0;
  uint32_t compute_units = 0;
  uint64_t global_mem_bytes = 0;
  uint64_t max_alloc_bytes = 0;
  size_t max_work_group_size = 0;
  bool correctly_rounded_divide = false;  // CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT for float
  // What zrak's kernels need of a device (docs/architecture.md, "Any OpenCL device"):
  std::string extensions;                 // CL_DEVICE_EXTENSIONS, space-separated
  bool available = false, compiler_available = false;
  cl_device_fp_config fp_config = 0;      // CL_DEVICE_SINGLE_FP_CONFIG
  uint64_t local_mem_bytes = 0;
  size_t max_parameter_bytes = 0;         // kernel arguments, all together
  bool little_endian = false;

  std::string type_name() const;  // "CPU", "GPU", "accelerator"
  std::string summary() const;    // "0: NVIDIA H100 (NVIDIA CUDA, OpenCL 3.0 CUDA)"
  bool has_extension(const std::string& name) const;
  // The pixel sums' 64-bit atomics (cl_khr_int64_base_atomics), unless ZRAK_NO_INT64_ATOMICS=1
  // asks for the 32-bit pair path that devices without them take (kernels/lib/accumulate.cl).
  bool use_int64_atomics() const;
  // Oclgrind, the simulated device the tests check kernels on: never chosen by default.
  bool is_simulator() const;
};

// What `device` lacks of what zrak's kernels need, one phrase each ("OpenCL C 1.2 (it has
// OpenCL C 1.1)"); empty when it can run them. 64-bit atomics are not among them: a device
// without them takes another path to the same image.
std::vector<std::string> missing_capabilities(const DeviceInfo& device);
// Throws zrak::Error naming the device and everything it lacks, before any kernel is built.
void require_capabilities(const DeviceInfo& device);

// Every device of every platform. Throws zrak::Error naming what was found (nothing) and
// how to install PoCL when there is no platform.
std::vector<DeviceInfo> list_devices();

// `spec` is "" (then ZRAK_DEVICE, then the first GPU, else the first device; a simulator
// only when there is nothing else), an index
// into list_devices(), or a case-insensitive substring of "platform device" names.
// Throws zrak::Error listing the devices found when nothing matches.
DeviceInfo select_device(const std::string& spec);

// Several devices for one frame (docs/architecture.md, "Several devices"): `spec` is "all"
// (every device of list_devices()), a comma-separated list of single specs ("0,1",
// "nvidia,pthread"), or one spec as select_device() takes it (then one device). "" reads
// ZRAK_DEVICE the same way, else the default device. Throws zrak::Error naming the spec and
// listing the devices when an item matches nothing, is empty, or names a device twice.
std::vector<DeviceInfo> select_devices(const std::string& spec);
// Whether `spec` asks for several devices ("all" or a list with a comma).
bool is_device_list(const std::string& spec);

class Program;

class ClContext {
 public:
  explicit ClContext(const DeviceInfo& device);
  ~ClContext();
  ClContext(const ClContext&) = delete;
  ClContext& operator=(const ClContext&) = delete;

  const DeviceInfo& device() const { return device_; }
  cl_context context() const { return context_.get(); }
  cl_command_queue queue() const { return queue_.get(); }
  void finish() const;

  // Rays per work item in the traversal kernels: 16 (a SIMD packet) on CPU devices, 1 on
  // GPUs and others (a device calling itself both, as Oclgrind does, is a GPU);
  // ZRAK_PACKET_WIDTH=1|8|16 overrides.
  int default_packet_width() const;

  // zrak's kernel program (kernels/zrak.cl) for a packet width (0: the default) and a kd-tree
  // traversal stack of kd_stack entries (0: ZK_KD_MAX_DEPTH + 1, enough for any tree), built
  // on first use, from the cache if it can.
  Program& program(int packet_width = 0, int kd_stack = 0);

 private:
  DeviceInfo device_;
  ClHandle<cl_context> context_;
  ClHandle<cl_command_queue> queue_;
  std::map<std::pair<int, int>, std::unique_ptr<Program>> programs_;  // by packet width, stack
};

// One context per device of select_devices(), opened in order: what a Renderer shares a
// frame among (Renderer(contexts.get(), scene)).
class ClContexts {
 public:
  explicit ClContexts(const std::vector<DeviceInfo>& devices);
  const std::vector<ClContext*>& get() const { return pointers_; }
  ClContext& front() const { return *pointers_.front(); }
  size_t size() const { return pointers_.size(); }
  // "pthread-haswell-AMD EPYC", or "0: A, 1: B" for several.
  std::string names() const;

 private:
  std::vector<std::unique_ptr<ClContext>> owned_;
  std::vector<ClContext*> pointers_;
};

}  // namespace zrak
