// The `zrak` verbs, one function each (main.cpp parses the command line).
#pragma once

#include <string>
#include <vector>

#include "host/scene/scene.h"
#include "host/scene/scene_file.h"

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
  std::string shadows;   // --shadows filtered|opaque ("" the scene's settings)
  bool preview = false;  // colour × |N·V| only (host/render/preview.h)
  bool strict = false;   // --strict (Scene::strict)
  std::vector<float> view;  // --view AZIMUTH,ELEVATION (empty: the default)
  bool has_time = false;  // --time: one frame of an animated scene at `time` seconds
  double time = 0.0;
  std::string frames;     // --frames A:B (or all): a sequence, `out` a pattern with %d
  std::string samples;    // --samples A:B: only samples A … B−1 of the --spp (tools/zrak/slice.h)
  std::string sums;       // --sums FILE: the pixel sums as a .zsum slice (docs/zsum-format.md)
  std::string skinning = "smooth";  // --skinning: characters' skins rigid or smooth
};
int run_render(const RenderOptions& o);
// Scene settings with the options' overrides.
RenderSettings settings_for(const Scene& scene, const RenderOptions& o);
// --strict and --view as load options.
LoadOptions load_options(const RenderOptions& o);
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

// `zrak frames SCENE` (animate.cpp): how many frames an animated scene has, on one line
// ("800 frames, 0.000 … 19.975 s"), for tools/zrak_farm.py's --frames all.
struct FramesOptions {
  std::string input, root;
};
int run_frames(const FramesOptions& o);

// `zrak merge A.zsum B.zsum … -o OUT` (merge.cpp): slices of one render's samples into its image.
struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
};
int run_merge(const MergeOptions& o);

}  // namespace zrak::cli
