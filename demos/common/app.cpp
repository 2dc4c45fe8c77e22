#include "demos/common/app.h"

#include <cstdio>
#include <exception>
#include <optional>

#include "demos/common/headless.h"
#include "demos/common/options.h"
#include "demos/common/window.h"

namespace zrak::demo {

int run_demo_app(int argc, char** argv, const std::string& demo_name) {
  Options o;
  if (const std::optional<int> exit_code = parse_options(argc, argv, demo_name, o)) return *exit_code;
  try {
    return o.headless ? run_headless(o, demo_name) : run_window(o, demo_name);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "zrak-%s: %s\n", demo_name.c_str(), e.what());
    return 1;
  }
}

}  // namespace zrak::demo
