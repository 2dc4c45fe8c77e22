#include "tests/support/cl_fixture.h"

#include <memory>

#include "host/core/check.h"

namespace zrak {

ClContext& test_cl_context() {
  static std::unique_ptr<ClContext> context = std::make_unique<ClContext>(select_device(""));
  return *context;
}

namespace {

std::vector<DeviceInfo> two_alike_devices() {
  const std::vector<DeviceInfo> all = list_devices();
  for (size_t i = 0; i < all.size(); ++i)
    for (size_t j = i + 1; j < all.size(); ++j)
      if (all[i].platform_name == all[j].platform_name && all[i].name == all[j].name &&
          all[i].driver_version == all[j].driver_version)
        return {all[i], all[j]};
  throw Error("the multi-device tests need two devices of one kind; found " + std::to_string(all.size()) +
              " (run them through CTest, or with POCL_DEVICES=\"pthread pthread\")");
}

}  // namespace

const ClContexts& test_two_cl_contexts() {
  static const std::unique_ptr<ClContexts> contexts = std::make_unique<ClContexts>(two_alike_devices());
  return *contexts;
}

}  // namespace zrak
