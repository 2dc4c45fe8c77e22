// The `zrak` verbs, one function each (main.cpp parses the command line).
#pragma once

#include <string>

#include "host/scene/scene.h"

namespace zrak::cli {

struct TraceOptions {
  std::string mesh, rays, out, device;
  bool any = false;
};
int run_trace(const TraceOptions& o);

struct RenderOptions {
  std::string input, out, device;
  std::string root;  // --root: read only files inside it ("" anywhere)
  int width = 0, height = 0;  // 0: the scene's settings
  // Negative: the scene's settings.
  int spp = -1, area_samples = -1, glossy_samples = -1, depth = -1, tile = -1;
  long long seed = -1;
  bool preview = false;  // colour × |N·V| only (host/render/preview.h)
  bool has_time = false;  // --time: one frame of an animated scene at `time` seconds
  double time = 0.0;
  std::string frames;     // --frames A:B (or all): a sequence, `out` a pattern with %d
  std::string skinning = "smooth";  // --skinning: characters' skins rigid or smooth
};
int run_render(const RenderOptions& o);
// Scene settings with the options' overrides.
RenderSettings settings_for(const Scene& scene, const RenderOptions& o);
// --time / --frames (animate.cpp).
int run_render_animation(const RenderOptions& o);

struct BartOptions {
  std::string input, out_dir, frames = "all", device, csv;
  std::string root;  // --root
  int width = 0, height = 0;
  bool rebuild = false;  // also time one flat kd-tree rebuilt per frame
};
int run_bart(const BartOptions& o);

int run_devices();

// `zrak compare A B` (compare.cpp): the largest and mean difference and how many pixels differ.
struct CompareOptions {
  std::string a, b;
};
int run_compare(const CompareOptions& o);

}  // namespace zrak::cli
