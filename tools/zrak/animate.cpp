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

namespace zrak::cli {

int run_render_animation(const RenderOptions& o) {
  AnimatedScene a = load_animated_scene(o.input, parse_skinning(o.skinning));
  const RenderSettings settings = settings_for(a.scene, o);
  const ClContexts devices(select_devices(o.device));
  Renderer renderer(devices.get(), a.scene);
  std::vector<float> rgb;
  if (o.frames.empty()) {  // --time T, or an AFF scene at 0 s
    check_writable_path(o.out);
    const FrameTimes f = render_frame(a, renderer, settings, 0, o.time, &rgb);
    write_image(o.out, settings.width, settings.height, rgb);
    std::printf("zrak render: %s at %.3f s → %s, %dx%d on %s: update %.2f ms, render %.1f ms\n", o.input.c_str(),
                o.time, o.out.c_str(), settings.width, settings.height, devices.names().c_str(), f.update_ms(),
                f.render_ms);
    return 0;
  }
  if (!a.animated()) throw Error(o.input + ": nothing in it moves; --frames needs an AFF scene or a character");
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

}  // namespace zrak::cli
