#include "tests/support/cl_fixture.h"

#include <memory>

namespace zrak {

ClContext& test_cl_context() {
  static std::unique_ptr<ClContext> context = std::make_unique<ClContext>(select_device(""));
  return *context;
}

}  // namespace zrak
