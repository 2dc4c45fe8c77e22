// What `zrak render --time/--frames` and `zrak bart` share (frames.h).
#include "tools/zrak/frames.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/timing.h"

namespace zrak::cli {


// "all", "A:B" (inclusive) or "N", within the animation's frame_count frames.
FrameRange parse_frames(const std::string& spec, int frame_count, const std::string& source) {
  FrameRange r{0, frame_count - 1};
  if (spec == "all") {
    // A file may claim any number of frames (AFF allows 2^30): "all" of a billion would
    // render until killed, so past this many the range must be asked for.
    constexpr int kMaxAll = 100000;
    if (frame_count > kMaxAll)
      throw Error("--frames all: " + source + " has " + std::to_string(frame_count) +
                  " frames, more than 'all' renders (" + std::to_string(kMaxAll) + "); give a range A:B");
  } else {
    const std::smatch m = [&] {
      std::smatch match;
      static const std::regex pattern(R"((\d{1,9})(?::(\d{1,9}))?)");  // 9 digits: within int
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

// One frame: animate, update the renderer, render.
FrameTimes render_frame(AnimatedScene& a, Renderer& renderer, const RenderSettings& settings, int frame, double t,
                        std::vector<float>* rgb) {
  FrameTimes ft;
  ft.frame = frame;
  ft.seconds = t;
  auto t0 = Clock::now();
  a.apply(t);
  ft.animate_ms = ms_since(t0);
  const Renderer::DeformTimes deform = renderer.update_sub_scenes(a.scene.sub_scenes, a.deforming);
  ft.deform_ms = deform.total_ms();
  ft.deform_bake_ms = deform.bake_ms, ft.deform_build_ms = deform.build_ms, ft.deform_upload_ms = deform.upload_ms;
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

void print_summary(const std::vector<FrameTimes>& frames, double total_ms, bool rebuild) {
  std::vector<double> anim, deform, bake, build, up, tlas, upload, update, render, flat;
  size_t rays = 0;
  double render_total = 0.0, update_total = 0.0;
  for (const FrameTimes& f : frames) {
    anim.push_back(f.animate_ms), deform.push_back(f.deform_ms), bake.push_back(f.deform_bake_ms), build.push_back(f.deform_build_ms),
        up.push_back(f.deform_upload_ms), tlas.push_back(f.tlas_ms), upload.push_back(f.upload_ms);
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
  if (!deform.empty() && *std::max_element(deform.begin(), deform.end()) > 0.0)
    std::printf("    deforming sub-scenes (in the update): bake %.3f + kd-tree %.3f + upload %.3f; total %.3f %s\n",
                median(bake), median(build), median(up), median(deform), range(deform).c_str());
  std::printf("    render: %.1f %s\n", median(render), range(render).c_str());
  if (rebuild)
    std::printf("    one flat kd-tree rebuilt instead (bake every instance + build): %.1f %s — %.0f× the update\n",
                median(flat), range(flat).c_str(), median(update) > 0 ? median(flat) / median(update) : 0.0);
}

void write_csv(const std::string& path, const std::vector<FrameTimes>& frames) {
  std::string text = "frame,seconds,animate_ms,tlas_ms,upload_ms,render_ms,rebuild_ms,rays,deform_ms\n";
  char line[256];
  for (const FrameTimes& f : frames) {
    std::snprintf(line, sizeof line, "%d,%.6f,%.4f,%.4f,%.4f,%.3f,%.3f,%zu,%.4f\n", f.frame, f.seconds,
                  f.animate_ms, f.tlas_ms, f.upload_ms, f.render_ms, f.rebuild_ms, f.rays, f.deform_ms);
    text += line;
  }
  write_file_atomic(path, text.data(), text.size());
}

}  // namespace zrak::cli
