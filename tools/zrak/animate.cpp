// `zrak render --time/--frames`: an animated scene's frame at a time, or a range of frames
// into numbered files (frames.h has what it shares with `zrak bart`).
#include <cstdio>
#include <string>
#include <vector>

#include "host/animated/animated_scene.h"
#include "host/cl/context.h"
#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/image_io.h"
#include "host/core/timing.h"
#include "host/render/renderer.h"
#include "tools/zrak/commands.h"
#include "tools/zrak/frames.h"
#include "tools/zrak/progress.h"
#include "tools/zrak/slice.h"

namespace zrak::cli {

int run_render_animation(const RenderOptions& o) {
  if (!o.frames.empty() && !o.sums.empty())
    throw Error("--sums writes one frame's pixel sums: not with --frames (give --time T)");
  AnimatedScene a = load_animated_scene(o.input, load_options(o), parse_skinning(o.skinning));
  if (!a.scene.default_view.empty())
    std::printf("zrak render: the model's camera, for a scene file: \"camera\": %s\n", a.scene.default_view.c_str());
  const RenderSettings full = settings_for(a.scene, o);
  const SampleSlice slice = parse_sample_slice(o.samples, full.samples_per_pixel);
  const RenderSettings settings = slice_settings(full, slice);  // the whole render without --samples
  const ClContexts devices(select_devices(o.device));
  Renderer renderer(devices.get(), a.scene);
  std::vector<float> rgb;
  if (o.frames.empty()) {  // --time T, or an AFF scene at 0 s
    if (!o.out.empty()) check_writable_path(o.out);
    if (!o.sums.empty()) check_writable_path(o.sums);
    const FrameTimes f = render_frame(a, renderer, settings, 0, o.time, &rgb);
    if (!o.out.empty()) write_image(o.out, settings.width, settings.height, rgb);
    // After render_frame: the scene as the frame's time placed it.
    if (!o.sums.empty()) write_slice_sums(o.sums, a.scene, full, slice, renderer, devices.names());
    const std::string outputs = o.out.empty() ? o.sums : o.sums.empty() ? o.out : o.out + " and " + o.sums;
    std::printf("zrak render: %s at %.3f s → %s, %dx%d on %s: update %.2f ms, render %.1f ms\n", o.input.c_str(),
                o.time, outputs.c_str(), settings.width, settings.height, devices.names().c_str(), f.update_ms(),
                f.render_ms);
    if (!o.samples.empty()) std::printf("  samples %u:%u of %u\n", slice.first, slice.end, slice.total);
    return 0;
  }
  if (!a.animated()) throw Error(o.input + ": nothing in it moves; --frames needs an AFF scene or a character");
  if (o.out.empty()) throw Error("--frames writes images: give -o DIR/frame_%04d.png");
  const FrameRange range = parse_frames(o.frames, a.frame_count, o.input);
  create_parent_directory(frame_path(o.out, range.first));
  check_writable_path(frame_path(o.out, range.first));
  std::printf("zrak render: %s, frames %d:%d of %d (%.3f … %.3f s), %dx%d on %s\n", o.input.c_str(), range.first,
              range.last, a.frame_count, a.frame_time(range.first), a.frame_time(range.last), settings.width,
              settings.height, devices.names().c_str());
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

int run_frames(const FramesOptions& o) {
  set_read_root(o.root);
  const AnimatedScene a = load_animated_scene(o.input);
  if (!a.animated()) throw Error(o.input + ": nothing in it moves (one frame); render it with zrak render");
  std::printf("%d frames, %.3f … %.3f s%s\n", a.frame_count, a.frame_time(0), a.frame_time(a.frame_count - 1),
              a.aff ? ", BART (zrak bart)" : "");
  return 0;
}

}  // namespace zrak::cli
