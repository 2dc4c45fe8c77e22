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
  int width = 0, height = 0;  // 0: the scene's settings
  // Negative: the scene's settings.
  int spp = -1, area_samples = -1, glossy_samples = -1, depth = -1, tile = -1;
  long long seed = -1;
  bool preview = false;  // colour × |N·V| only (host/render/preview.h)
};
int run_render(const RenderOptions& o);

int run_devices();

}  // namespace zrak::cli
