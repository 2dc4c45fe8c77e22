// The `zrak` verbs, one function each (main.cpp parses the command line).
#pragma once

#include <string>

namespace zrak::cli {

struct TraceOptions {
  std::string mesh, rays, out, device;
  bool any = false;
};
int run_trace(const TraceOptions& o);

struct RenderOptions {
  std::string input, out, device;
  int width = 1024, height = 1024;
};
int run_render(const RenderOptions& o);

int run_devices();

}  // namespace zrak::cli
