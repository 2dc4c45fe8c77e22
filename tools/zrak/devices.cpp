// `zrak devices`: every OpenCL platform and device, and the one zrak takes by default.
#include <cstdio>
#include <iostream>

#include "host/cl/context.h"
#include "tools/zrak/commands.h"

namespace zrak::cli {

int run_devices() {
  const std::vector<DeviceInfo> devices = list_devices();
  std::string platform;
  for (const DeviceInfo& d : devices) {
    if (d.platform_name != platform) {
      platform = d.platform_name;
      std::cout << "platform: " << d.platform_name << " (" << d.platform_version << ")\n";
    }
    std::printf("  %d: %s [%s]\n", d.index, d.name.c_str(), d.type_name().c_str());
    std::printf("     vendor %s, %s, driver %s, %s\n", d.vendor.c_str(), d.version.c_str(), d.driver_version.c_str(),
                d.c_version.c_str());
    std::printf("     %u compute units, %.1f GiB memory, max allocation %.1f GiB\n", d.compute_units,
                static_cast<double>(d.global_mem_bytes) / (1 << 30), static_cast<double>(d.max_alloc_bytes) / (1 << 30));
    const std::vector<std::string> lacks = missing_capabilities(d);
    if (!lacks.empty()) {
      std::string all;
      for (const std::string& l : lacks) all += (all.empty() ? "" : "; ") + l;
      std::printf("     zrak: cannot run here, it lacks %s\n", all.c_str());
    } else {
      std::printf("     zrak: can run here, pixel sums by %s\n",
                  d.use_int64_atomics() ? "64-bit atomics" : "32-bit atomic pairs (no 64-bit atomics)");
    }
  }
  // ZRAK_DEVICE may name several (all, 0,1): the default is then all of them.
  std::string chosen;
  for (const DeviceInfo& d : select_devices("")) chosen += (chosen.empty() ? "" : ",") + std::to_string(d.index);
  std::cout << "default: " << chosen << " (--device N|substring|all|N,M or ZRAK_DEVICE to choose)\n";
  return 0;
}

}  // namespace zrak::cli
