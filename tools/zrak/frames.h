// What `zrak render --time/--frames` (animate.cpp) and `zrak bart` (bart.cpp) share: frame
// ranges and file patterns, one frame rendered and timed, the summary and the CSV.
// Each frame: the animation (AnimatedScene::apply), the deforming sub-scenes' trees rebuilt
// and uploaded (Renderer::update_sub_scenes), the top level rebuilt and uploaded
// (Renderer::set_instances), then the frame rendered; the first three are the update.
#pragma once

#include <string>
#include <vector>

#include "host/animated/animated_scene.h"
#include "host/render/renderer.h"

namespace zrak::cli {

struct FrameRange {
  int first = 0, last = 0;
};

// "all", "A:B" (inclusive) or "N", within the animation's frame_count frames.
FrameRange parse_frames(const std::string& spec, int frame_count, const std::string& source);

// `pattern` with one printf integer conversion (frame_%04d.png) filled in with `frame`.
std::string frame_path(const std::string& pattern, int frame);

void create_parent_directory(const std::string& path);

struct FrameTimes {
  int frame = 0;
  double seconds = 0.0, animate_ms = 0.0, tlas_ms = 0.0, upload_ms = 0.0, render_ms = 0.0, rebuild_ms = 0.0;
  double deform_ms = 0.0;  // deforming sub-scenes: bake + kd-tree + upload (Renderer::update_sub_scenes)
  double deform_bake_ms = 0.0, deform_build_ms = 0.0, deform_upload_ms = 0.0;  // its parts
  size_t rays = 0;
  double update_ms() const { return animate_ms + deform_ms + tlas_ms + upload_ms; }
};

// One frame: animate, update the renderer, render (into *rgb).
FrameTimes render_frame(AnimatedScene& a, Renderer& renderer, const RenderSettings& settings, int frame, double t,
                        std::vector<float>* rgb);

// The totals and per-frame medians [min … max]; `rebuild`: with the flat rebuild's times.
void print_summary(const std::vector<FrameTimes>& frames, double total_ms, bool rebuild);

void write_csv(const std::string& path, const std::vector<FrameTimes>& frames);

}  // namespace zrak::cli
