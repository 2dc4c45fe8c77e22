#include "host/cl/context.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <sstream>

#include "host/cl/error.h"
#include "host/cl/kernel_source.h"
#include "host/cl/program.h"
#include "host/core/check.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {
namespace {

std::string platform_string(cl_platform_id p, cl_platform_info what) {
  size_t n = 0;
  ZK_CL_CHECK(clGetPlatformInfo(p, what, 0, nullptr, &n));
  std::string s(n, '\0');
  ZK_CL_CHECK(clGetPlatformInfo(p, what, n, s.data(), nullptr));
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string device_string(cl_device_id d, cl_device_info what) {
  size_t n = 0;
  ZK_CL_CHECK(clGetDeviceInfo(d, what, 0, nullptr, &n));
  std::string s(n, '\0');
  ZK_CL_CHECK(clGetDeviceInfo(d, what, n, s.data(), nullptr));
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  return s;
}

template <typename T>
T device_value(cl_device_id d, cl_device_info what) {
  T v{};
  ZK_CL_CHECK(clGetDeviceInfo(d, what, sizeof v, &v, nullptr));
  return v;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

const char* kInstallHint =
    "install an OpenCL driver; for the CPU: apt-get install pocl-opencl-icd ocl-icd-opencl-dev "
    "(then `zrak devices` or `clinfo` should list it)";

std::string list_for_message(const std::vector<DeviceInfo>& devices) {
  std::ostringstream s;
  for (const DeviceInfo& d : devices) s << "\n  " << d.summary();
  return s.str();
}

}  // namespace

std::string DeviceInfo::type_name() const {
  if (type & CL_DEVICE_TYPE_GPU) return "GPU";
  if (type & CL_DEVICE_TYPE_CPU) return "CPU";
  if (type & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  return "other";
}

std::string DeviceInfo::summary() const {
  return std::to_string(index) + ": " + name + " [" + type_name() + "] (" + platform_name + ", " +
         version + ")";
}

bool DeviceInfo::has_extension(const std::string& ext) const {
  std::istringstream words(extensions);
  std::string w;
  while (words >> w)
    if (w == ext) return true;
  return false;
}

bool DeviceInfo::use_int64_atomics() const {
  const char* off = std::getenv("ZRAK_NO_INT64_ATOMICS");
  if (off != nullptr && *off != '\0' && std::string(off) != "0") return false;
  return has_extension("cl_khr_int64_base_atomics");
}

bool DeviceInfo::is_simulator() const { return lower(platform_name).find("oclgrind") != std::string::npos; }

namespace {

// "OpenCL C 1.2 PoCL" → 102; 0 when it does not say.
int c_version_number(const std::string& c_version) {
  const std::string prefix = "OpenCL C ";
  int major = 0, minor = 0;
  if (c_version.compare(0, prefix.size(), prefix) != 0 ||
      std::sscanf(c_version.c_str() + prefix.size(), "%d.%d", &major, &minor) != 2)
    return 0;
  return major * 100 + minor;
}

// The most argument bytes a kernel of zrak's takes: shade_surface's 22 buffers, a local
// buffer and two counts beside the frame, with room for one more buffer.
constexpr size_t kKernelArgumentBytes = 25 * sizeof(cl_ulong) + sizeof(DevFrame);
// shade_surface's queue-slot scan on the GPU path: two counts per work item, twice, and the
// group's two bases.
constexpr uint64_t kLocalMemoryBytes = (2 * kMaxWorkGroupItems + 1) * 2 * sizeof(cl_uint);

}  // namespace

std::vector<std::string> missing_capabilities(const DeviceInfo& d) {
  std::vector<std::string> lacks;
  if (!d.available) lacks.push_back("to be available (CL_DEVICE_AVAILABLE is false)");
  if (!d.compiler_available) lacks.push_back("an OpenCL C compiler (zrak builds its kernels from source)");
  if (const int v = c_version_number(d.c_version); v < 102)
    lacks.push_back("OpenCL C 1.2 (it has " + (d.c_version.empty() ? std::string("none") : d.c_version) + ")");
  // The traversal relies on IEEE infinities and NaNs for axis-parallel rays, and on
  // round-to-nearest to compute what the host reference computes.
  if (!(d.fp_config & CL_FP_INF_NAN)) lacks.push_back("IEEE infinities and NaNs in float arithmetic");
  if (!(d.fp_config & CL_FP_ROUND_TO_NEAREST)) lacks.push_back("round-to-nearest float arithmetic");
  if (d.max_parameter_bytes < kKernelArgumentBytes)
    lacks.push_back(std::to_string(kKernelArgumentBytes) + " bytes of kernel arguments (it takes " +
                    std::to_string(d.max_parameter_bytes) + ")");
  if (d.local_mem_bytes < kLocalMemoryBytes)
    lacks.push_back(std::to_string(kLocalMemoryBytes) + " bytes of local memory (it has " +
                    std::to_string(d.local_mem_bytes) + ")");
  if (d.max_work_group_size < 1) lacks.push_back("work-groups of at least one item");
  return lacks;
}

void require_capabilities(const DeviceInfo& d) {
  const std::vector<std::string> lacks = missing_capabilities(d);
  if (lacks.empty()) return;
  std::string message = "device " + d.summary() + " cannot run zrak's kernels: it lacks ";
  for (size_t i = 0; i < lacks.size(); ++i) message += (i > 0 ? "; " : "") + lacks[i];
  throw Error(message);
}

std::vector<DeviceInfo> list_devices() {
  cl_uint num_platforms = 0;
  const cl_int err = clGetPlatformIDs(0, nullptr, &num_platforms);
  if (err == -1001 /* CL_PLATFORM_NOT_FOUND_KHR */ || (err == CL_SUCCESS && num_platforms == 0))
    throw Error(std::string("no OpenCL platform found: ") + kInstallHint);
  if (err != CL_SUCCESS) throw ClError(err, "clGetPlatformIDs (listing OpenCL platforms)");

  std::vector<cl_platform_id> platforms(num_platforms);
  ZK_CL_CHECK(clGetPlatformIDs(num_platforms, platforms.data(), nullptr));

  std::vector<DeviceInfo> out;
  for (cl_platform_id p : platforms) {
    cl_uint n = 0;
    if (clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 0, nullptr, &n) != CL_SUCCESS || n == 0) continue;
    std::vector<cl_device_id> ids(n);
    ZK_CL_CHECK(clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, n, ids.data(), nullptr));
    for (cl_device_id id : ids) {
      DeviceInfo d;
      d.index = static_cast<int>(out.size());
      d.platform = p;
      d.device = id;
      d.platform_name = platform_string(p, CL_PLATFORM_NAME);
      d.platform_version = platform_string(p, CL_PLATFORM_VERSION);
      d.name = device_string(id, CL_DEVICE_NAME);
      d.vendor = device_string(id, CL_DEVICE_VENDOR);
      d.version = device_string(id, CL_DEVICE_VERSION);
      d.driver_version = device_string(id, CL_DRIVER_VERSION);
      d.c_version = device_string(id, CL_DEVICE_OPENCL_C_VERSION);
      d.type = device_value<cl_device_type>(id, CL_DEVICE_TYPE);
      d.compute_units = device_value<cl_uint>(id, CL_DEVICE_MAX_COMPUTE_UNITS);
      d.global_mem_bytes = device_value<cl_ulong>(id, CL_DEVICE_GLOBAL_MEM_SIZE);
      d.max_alloc_bytes = device_value<cl_ulong>(id, CL_DEVICE_MAX_MEM_ALLOC_SIZE);
      d.max_work_group_size = device_value<size_t>(id, CL_DEVICE_MAX_WORK_GROUP_SIZE);
      d.fp_config = device_value<cl_device_fp_config>(id, CL_DEVICE_SINGLE_FP_CONFIG);
      d.correctly_rounded_divide = (d.fp_config & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT) != 0;
      d.extensions = device_string(id, CL_DEVICE_EXTENSIONS);
      d.available = device_value<cl_bool>(id, CL_DEVICE_AVAILABLE) != CL_FALSE;
      d.compiler_available = device_value<cl_bool>(id, CL_DEVICE_COMPILER_AVAILABLE) != CL_FALSE;
      d.local_mem_bytes = device_value<cl_ulong>(id, CL_DEVICE_LOCAL_MEM_SIZE);
      d.max_parameter_bytes = device_value<size_t>(id, CL_DEVICE_MAX_PARAMETER_SIZE);
      d.little_endian = device_value<cl_bool>(id, CL_DEVICE_ENDIAN_LITTLE) != CL_FALSE;
      out.push_back(d);
    }
  }
  if (out.empty())
    throw Error("OpenCL platform(s) found (" + std::to_string(num_platforms) +
                ") but no device on any of them: " + kInstallHint);
  return out;
}

namespace {

std::string trimmed(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// One item of a device list: an index or a name substring, as select_device() reads them;
// `context` ("--device '0,7'") opens the message.
DeviceInfo find_listed_device(const std::vector<DeviceInfo>& devices, const std::string& item,
                              const std::string& context) {
  const bool numeric = std::all_of(item.begin(), item.end(), [](unsigned char c) { return std::isdigit(c); });
  if (numeric) {
    const long i = item.size() <= 9 ? std::strtol(item.c_str(), nullptr, 10) : -1;
    if (i >= 0 && i < static_cast<long>(devices.size())) return devices[static_cast<size_t>(i)];
    throw Error(context + ": no device with index " + item + "; found:" + list_for_message(devices));
  }
  const std::string needle = lower(item);
  for (const DeviceInfo& d : devices)
    if (lower(d.platform_name + " " + d.name + " " + d.vendor).find(needle) != std::string::npos) return d;
  throw Error(context + ": no device name contains '" + item + "'; found:" + list_for_message(devices));
}

// The device spec given, else ZRAK_DEVICE's; *origin names where it came from for messages.
std::string device_spec(const std::string& given, std::string* origin) {
  *origin = "--device";
  if (given.empty())
    if (const char* env = std::getenv("ZRAK_DEVICE"); env != nullptr && *env != '\0') {
      *origin = "ZRAK_DEVICE";
      return env;
    }
  return given;
}

}  // namespace

DeviceInfo select_device(const std::string& spec_arg) {
  const std::vector<DeviceInfo> devices = list_devices();
  std::string origin;
  const std::string spec = device_spec(spec_arg, &origin);
  if (spec.empty()) {
    // A GPU, else the first device; a simulator (Oclgrind, if registered with the loader)
    // calls itself a GPU but runs ~10⁵ times slower: only when asked for, or alone.
    for (const DeviceInfo& d : devices)
      if ((d.type & CL_DEVICE_TYPE_GPU) && !d.is_simulator()) return d;
    for (const DeviceInfo& d : devices)
      if (!d.is_simulator()) return d;
    return devices.front();
  }
  // A list would otherwise be read as a name that nothing contains: say what is wrong.
  if (is_device_list(spec))
    throw Error(origin + " '" + spec + "': this runs on one device (several share a frame in zrak render, bart, "
                "bench --scene, bench --demos and the demos); give one index or name");
  return find_listed_device(devices, spec, origin + " '" + spec + "'");
}

bool is_device_list(const std::string& spec) {
  return lower(trimmed(spec)) == "all" || spec.find(',') != std::string::npos;
}

std::vector<DeviceInfo> select_devices(const std::string& spec_arg) {
  std::string origin;
  const std::string spec = device_spec(spec_arg, &origin);
  if (!is_device_list(spec)) return {select_device(spec_arg)};
  const std::vector<DeviceInfo> devices = list_devices();
  if (lower(trimmed(spec)) == "all") return devices;
  const std::string context = origin + " '" + spec + "'";
  std::vector<DeviceInfo> out;
  for (size_t begin = 0;;) {
    const size_t comma = spec.find(',', begin);
    const size_t length = comma == std::string::npos ? std::string::npos : comma - begin;
    const std::string item = trimmed(spec.substr(begin, length));
    if (item.empty()) throw Error(context + ": an empty item in the list (expected e.g. 0,1 or all)");
    const DeviceInfo d = find_listed_device(devices, item, context);
    // Two contexts on one device would only split its time between them.
    for (const DeviceInfo& o : out)
      if (o.index == d.index)
        throw Error(context + ": device " + std::to_string(d.index) + " (" + d.name + ") is named twice; found:" +
                    list_for_message(devices));
    out.push_back(d);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return out;
}

namespace {

// ZRAK_DEVICE_MEMORY=N[K|M|G]: the device memory zrak may use, and so its largest buffer
// (a shared GPU, or a small device's limits tried on a large one).
void apply_memory_limit(DeviceInfo& d) {
  const char* env = std::getenv("ZRAK_DEVICE_MEMORY");
  if (env == nullptr || *env == '\0') return;
  char* end = nullptr;
  const double value = std::strtod(env, &end);
  double scale = 1.0;
  const std::string unit = lower(end);
  if (unit == "k") scale = 1024.0;
  else if (unit == "m") scale = 1024.0 * 1024.0;
  else if (unit == "g") scale = 1024.0 * 1024.0 * 1024.0;
  if (end == env || !(value >= 1.0) || !(unit.empty() || unit == "k" || unit == "m" || unit == "g"))
    throw Error(std::string("ZRAK_DEVICE_MEMORY='") + env + "': expected a number of bytes, optionally with K, M or G");
  const uint64_t bytes = static_cast<uint64_t>(value * scale);
  d.global_mem_bytes = std::min<uint64_t>(d.global_mem_bytes, bytes);
  d.max_alloc_bytes = std::min<uint64_t>(d.max_alloc_bytes, bytes);
}

}  // namespace

ClContext::ClContext(const DeviceInfo& device) : device_(device) {
  require_capabilities(device_);
  apply_memory_limit(device_);
  cl_int err = CL_SUCCESS;
  const cl_context_properties props[] = {CL_CONTEXT_PLATFORM,
                                         reinterpret_cast<cl_context_properties>(device.platform), 0};
  context_.reset(clCreateContext(props, 1, &device_.device, nullptr, nullptr, &err));
  if (err != CL_SUCCESS) throw ClError(err, "clCreateContext on " + device_.name);
  // clCreateCommandQueue is deprecated in 2.0 but is the 1.2 call every driver has.
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#endif
  queue_.reset(clCreateCommandQueue(context_.get(), device_.device, CL_QUEUE_PROFILING_ENABLE, &err));
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
  if (err != CL_SUCCESS) throw ClError(err, "clCreateCommandQueue on " + device_.name);
}

ClContext::~ClContext() = default;

void ClContext::finish() const { ZK_CL_CHECK(clFinish(queue_.get())); }

int ClContext::default_packet_width() const {
  if (const char* env = std::getenv("ZRAK_PACKET_WIDTH"); env != nullptr && *env != '\0') {
    const std::string v(env);
    if (v == "1" || v == "8" || v == "16") return std::stoi(v);
    throw Error("ZRAK_PACKET_WIDTH='" + v + "': expected 1, 8 or 16");
  }
  return (device_.type & CL_DEVICE_TYPE_CPU) && !(device_.type & CL_DEVICE_TYPE_GPU) ? 16 : 1;
}

Program& ClContext::program(int packet_width, int kd_stack) {
  if (packet_width == 0) packet_width = default_packet_width();
  ZK_ASSERT(packet_width == 1 || packet_width == 8 || packet_width == 16, "packet width must be 1, 8 or 16");
  ZK_ASSERT(kd_stack >= 0 && kd_stack <= ZK_KD_MAX_DEPTH + 1, "kd-tree stack size");
  std::unique_ptr<Program>& p = programs_[{packet_width, kd_stack}];
  if (!p)
    p = std::make_unique<Program>(*this, kernel_program_source(), kernel_build_options(device_, packet_width, kd_stack));
  return *p;
}

ClContexts::ClContexts(const std::vector<DeviceInfo>& devices) {
  ZK_ASSERT(!devices.empty(), "ClContexts needs at least one device");
  for (const DeviceInfo& d : devices) {
    owned_.push_back(std::make_unique<ClContext>(d));
    pointers_.push_back(owned_.back().get());
  }
}

std::string ClContexts::names() const {
  if (pointers_.size() == 1) return pointers_.front()->device().name;
  std::string out;
  for (const ClContext* c : pointers_)
    out += (out.empty() ? "" : ", ") + std::to_string(c->device().index) + ": " + c->device().name;
  return out;
}

}  // namespace zrak
