// Animated scenes from the command line: `zrak render --time/--frames` and `zrak bart`.
// Each frame: the animation (AnimatedScene::apply), the top level rebuilt and uploaded
// (Renderer::set_instances), then the frame rendered; the first two are the update.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "host/accel/kdtree.h"
#include "host/cl/context.h"
#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/image_io.h"
#include "host/render/renderer.h"
#include "host/scene/animated_scene.h"
#include "host/scene/scene_geometry.h"
#include "tools/zrak/commands.h"
#include "tools/zrak/progress.h"

namespace zrak::cli {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct FrameRange {
  int first = 0, last = 0;
};

// "all", "A:B" (inclusive) or "N", within the animation's frame_count frames.
FrameRange parse_frames(const std::string& spec, int frame_count, const std::string& source) {
  FrameRange r{0, frame_count - 1};
  if (spec != "all") {
    const std::smatch m = [&] {
      std::smatch match;
      static const std::regex pattern(R"((\d+)(?::(\d+))?)");
      if (!std::regex_match(spec, match, pattern)) throw Error("--frames '" + spec + "': expected all, A:B or N");
      return match;
    }();
    r.first = std::stoi(m[1]);
    r.last = m[2].matched ? std::stoi(m[2]) : r.first;
  }
  if (r.first > r.last || r.last >= frame_count)
    throw Error("--frames '" + spec + "': " + source + " has frames 0:" + std::to_string(frame_count - 1));
  return r;
}

// `pattern` with one printf integer conversion (frame_%04d.png) filled in with `frame`.
std::string frame_path(const std::string& pattern, int frame) {
  static const std::regex one_conversion(R"(^[^%]*%0?\d*d[^%]*$)");
  if (!std::regex_match(pattern, one_conversion))
    throw Error("-o '" + pattern + "': a sequence needs a file name with one %d (e.g. out/frame_%04d.png)");
  char buffer[4096];
  std::snprintf(buffer, sizeof buffer, pattern.c_str(), frame);
  return buffer;
}

void create_parent_directory(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
}

struct FrameTimes {
  int frame = 0;
  double seconds = 0.0, animate_ms = 0.0, tlas_ms = 0.0, upload_ms = 0.0, render_ms = 0.0, rebuild_ms = 0.0;
  size_t rays = 0;
  double update_ms() const { return animate_ms + tlas_ms + upload_ms; }
};

// One frame: animate, update the renderer, render.
FrameTimes render_frame(AnimatedScene& a, Renderer& renderer, const RenderSettings& settings, int frame, double t,
                        std::vector<float>* rgb) {
  FrameTimes ft;
  ft.frame = frame;
  ft.seconds = t;
  auto t0 = Clock::now();
  a.apply(t);
  ft.animate_ms = ms_since(t0);
  const RayTracer::UpdateTimes update = renderer.set_instances(a.scene.instances);
  ft.tlas_ms = update.tlas_ms;
  ft.upload_ms = update.upload_ms;
  renderer.set_camera(a.scene.camera);
  renderer.set_lights(a.scene.lights);
  RenderStats stats;
  *rgb = renderer.render(settings, &stats);
  ft.render_ms = stats.total_ms;
  ft.rays = stats.camera_rays + stats.secondary_rays + stats.shadow_rays;
  return ft;
}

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

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void print_summary(const std::vector<FrameTimes>& frames, double total_ms, bool rebuild) {
  std::vector<double> anim, tlas, upload, update, render, flat;
  size_t rays = 0;
  double render_total = 0.0, update_total = 0.0;
  for (const FrameTimes& f : frames) {
    anim.push_back(f.animate_ms), tlas.push_back(f.tlas_ms), upload.push_back(f.upload_ms);
    update.push_back(f.update_ms()), render.push_back(f.render_ms), flat.push_back(f.rebuild_ms);
    rays += f.rays;
    render_total += f.render_ms;
    update_total += f.update_ms();
  }
  auto range = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? std::string("-") : "[" + std::to_string(v.front()).substr(0, 6) + " … " +
                                              std::to_string(v.back()).substr(0, 6) + "]";
  };
  std::printf("  %zu frames in %.2f s (%.2f FPS): update %.1f ms, render %.1f ms in all; %.2f Mrays/s while rendering\n",
              frames.size(), total_ms * 1e-3, frames.size() / (total_ms * 1e-3), update_total, render_total,
              render_total > 0 ? rays / render_total * 1e-3 : 0.0);
  std::printf("  per frame, median [min … max] ms:\n");
  std::printf("    update: animation %.3f %s, top level %.3f %s, upload %.3f %s; total %.3f\n", median(anim),
              range(anim).c_str(), median(tlas), range(tlas).c_str(), median(upload), range(upload).c_str(),
              median(update));
  std::printf("    render: %.1f %s\n", median(render), range(render).c_str());
  if (rebuild)
    std::printf("    one flat kd-tree rebuilt instead (bake every instance + build): %.1f %s — %.0f× the update\n",
                median(flat), range(flat).c_str(), median(update) > 0 ? median(flat) / median(update) : 0.0);
}

void write_csv(const std::string& path, const std::vector<FrameTimes>& frames) {
  std::string text = "frame,seconds,animate_ms,tlas_ms,upload_ms,render_ms,rebuild_ms,rays\n";
  char line[256];
  for (const FrameTimes& f : frames) {
    std::snprintf(line, sizeof line, "%d,%.6f,%.4f,%.4f,%.4f,%.3f,%.3f,%zu\n", f.frame, f.seconds, f.animate_ms,
                  f.tlas_ms, f.upload_ms, f.render_ms, f.rebuild_ms, f.rays);
    text += line;
  }
  write_file_atomic(path, text.data(), text.size());
}

}  // namespace

int run_render_animation(const RenderOptions& o) {
  AnimatedScene a = load_animated_scene(o.input);
  const RenderSettings settings = settings_for(a.scene, o);
  ClContext cl(select_device(o.device));
  Renderer renderer(cl, a.scene);
  std::vector<float> rgb;
  if (o.has_time) {
    check_writable_path(o.out);
    const FrameTimes f = render_frame(a, renderer, settings, 0, o.time, &rgb);
    write_image(o.out, settings.width, settings.height, rgb);
    std::printf("zrak render: %s at %.3f s → %s, %dx%d on %s: update %.2f ms, render %.1f ms\n", o.input.c_str(),
                o.time, o.out.c_str(), settings.width, settings.height, cl.device().name.c_str(), f.update_ms(),
                f.render_ms);
    return 0;
  }
  if (!a.animated()) throw Error(o.input + ": nothing in it moves; --frames needs an AFF scene or a character");
  const FrameRange range = parse_frames(o.frames, a.frame_count, o.input);
  create_parent_directory(frame_path(o.out, range.first));
  check_writable_path(frame_path(o.out, range.first));
  std::printf("zrak render: %s, frames %d:%d of %d (%.3f … %.3f s), %dx%d on %s\n", o.input.c_str(), range.first,
              range.last, a.frame_count, a.frame_time(range.first), a.frame_time(range.last), settings.width,
              settings.height, cl.device().name.c_str());
  std::vector<FrameTimes> frames;
  const auto t0 = Clock::now();
  for (int f = range.first; f <= range.last; ++f) {
    frames.push_back(render_frame(a, renderer, settings, f, a.frame_time(f), &rgb));
    write_image(frame_path(o.out, f), settings.width, settings.height, rgb);
    show_progress(static_cast<double>(f - range.first + 1) / (range.last - range.first + 1),
                  "frame " + std::to_string(f));
  }
  print_summary(frames, ms_since(t0), false);
  return 0;
}

int run_bart(const BartOptions& o) {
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
  ClContext cl(select_device(o.device));
  const auto t_setup = Clock::now();
  Renderer renderer(cl, a.scene);
  const double setup_ms = ms_since(t_setup);
  size_t triangles = 0;
  for (const KdBuildStats& s : renderer.tree_stats()) triangles += s.primitives;
  std::printf("zrak bart: %s, %zu sub-scenes, %zu instances, %zu primitives; frames %d:%d of %d, %dx%d, depth %d, "
              "on %s\n  load %.0f ms, setup (every sub-scene's kd-tree, upload) %.0f ms\n",
              o.input.c_str(), a.scene.sub_scenes.size(), a.scene.instances.size(), triangles, range.first,
              range.last, a.frame_count, settings.width, settings.height, settings.max_depth,
              cl.device().name.c_str(), load_ms, setup_ms);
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
