// `zrak bart`: BART's animated scenes timed by BART's rules — every frame in order, the
// update and the render per frame, and (--rebuild) what one flat kd-tree rebuilt per frame
// would cost instead.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "host/accel/kdtree.h"
#include "host/animated/animated_scene.h"
#include "host/cl/context.h"
#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/image_io.h"
#include "host/core/timing.h"
#include "host/render/renderer.h"
#include "host/scene/scene_geometry.h"
#include "tools/zrak/commands.h"
#include "tools/zrak/frames.h"
#include "tools/zrak/progress.h"

namespace zrak::cli {
namespace {

// What a renderer without instances would do every frame: bake every instance's geometry
// into one world-space mesh and build one kd-tree over it.
double flat_rebuild_ms(const Scene& scene) {
  const auto t0 = Clock::now();
  Scene flat;
  flat.source = scene.source;
  flat.meshes = scene.meshes;
  flat.spheres = scene.spheres;
  for (const Instance& in : scene.instances)
    for (MeshObject m : scene.sub_scenes[in.sub_scene].meshes) {
      m.world_from_object = in.world_from_object * m.world_from_object;
      flat.meshes.push_back(std::move(m));
    }
  const SceneGeometry g = bake_scene_geometry(flat);
  const KdTree tree = build_kdtree(g.mesh, g.spheres);
  return tree.nodes.empty() ? 0.0 : ms_since(t0);
}

}  // namespace

int run_bart(const BartOptions& o) {
  set_read_root(o.root);
  const auto t_load = Clock::now();
  AnimatedScene a = load_animated_scene(o.input);
  if (!a.aff) throw Error(o.input + ": zrak bart reads BART's AFF scenes (.aff)");
  const double load_ms = ms_since(t_load);
  RenderSettings settings = a.scene.settings;
  if (o.width > 0) settings.width = o.width, settings.height = o.height;
  const FrameRange range = parse_frames(o.frames, a.frame_count, o.input);
  const std::string pattern = o.out_dir.empty() ? "" : (std::filesystem::path(o.out_dir) / "frame_%04d.png").string();
  if (!pattern.empty()) {
    std::filesystem::create_directories(o.out_dir);
    check_writable_path(frame_path(pattern, range.first));
  }
  if (!o.csv.empty()) check_writable_path(o.csv);
  const ClContexts devices(select_devices(o.device));
  const auto t_setup = Clock::now();
  Renderer renderer(devices.get(), a.scene);
  const double setup_ms = ms_since(t_setup);
  size_t triangles = 0;
  for (const KdBuildStats& s : renderer.tree_stats()) triangles += s.primitives;
  std::printf("zrak bart: %s, %zu sub-scenes, %zu instances, %zu primitives; frames %d:%d of %d, %dx%d, depth %d, "
              "on %s\n  load %.0f ms, setup (every sub-scene's kd-tree, upload) %.0f ms\n",
              o.input.c_str(), a.scene.sub_scenes.size(), a.scene.instances.size(), triangles, range.first,
              range.last, a.frame_count, settings.width, settings.height, settings.max_depth,
              devices.names().c_str(), load_ms, setup_ms);
  std::vector<FrameTimes> frames;
  std::vector<float> rgb;
  double total_ms = 0.0;  // the animation as BART times it: every frame in order, no file writes
  for (int f = range.first; f <= range.last; ++f) {
    const auto t0 = Clock::now();
    FrameTimes ft = render_frame(a, renderer, settings, f, a.frame_time(f), &rgb);
    total_ms += ms_since(t0);
    if (o.rebuild) ft.rebuild_ms = flat_rebuild_ms(a.scene);
    frames.push_back(ft);
    if (!pattern.empty()) write_image(frame_path(pattern, f), settings.width, settings.height, rgb);
    show_progress(static_cast<double>(f - range.first + 1) / (range.last - range.first + 1),
                  "frame " + std::to_string(f));
  }
  print_summary(frames, total_ms, o.rebuild);
  if (!o.csv.empty()) write_csv(o.csv, frames);
  return 0;
}

}  // namespace zrak::cli
