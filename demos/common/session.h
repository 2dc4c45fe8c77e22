// One demo run, shared by the window and the headless run: the demo and its scene, the
// device and renderer, the user's controls and the script, and the frame loop's one step
//   input → demo->update(t, input, scene) → renderer.set_instances / set_camera /
//   set_lights → renderer.render(settings), or under progressive refinement
//   renderer.accumulate(settings) (--progressive N times), which adds the frame's samples to
//   the image so far while nothing that changes the image changed (Renderer::accumulate).
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "demos/common/demo.h"
#include "demos/common/input.h"
#include "demos/common/options.h"
#include "demos/common/script.h"
#include "host/cl/context.h"
#include "host/render/renderer.h"

namespace zrak::demo {

struct FrameResult {
  bool quit = false;
  bool screenshot = false;
  bool ok = false;  // the frame rendered (else `error` says why)
  std::string error;
};

class Session {
 public:
  // Builds the demo's scene, applies --size, loads --script, opens the device or devices
  // (--device N|substring, or several: all, 0,1 — they share each frame).
  Session(const Options& o, const std::string& demo_name);

  Demo& demo() { return *demo_; }
  Controls& controls() { return controls_; }
  const ClContexts& devices() const { return *devices_; }
  // Each device's DeviceInfo::summary(), "; " between them.
  std::string device_summary() const;
  const std::vector<float>& image() const { return image_; }
  int image_width() const { return image_w_; }
  int image_height() const { return image_h_; }
  const RenderStats& stats() const { return stats_; }
  double time() const { return time_; }
  double update_ms() const { return update_ms_; }
  double render_ms() const { return render_ms_; }
  double mrays_per_s() const;
  // Samples per pixel in image(): the frame's, or under progressive refinement every one
  // accumulated since the last change.
  int samples() const { return samples_; }

  // Frame f, dt seconds after the previous one (the animation's clock advances by dt unless
  // paused). `presses`: keys pressed this frame (with Shift held or not); `held`: what is
  // down now. A frame that throws is rethrown when `rethrow`, else reported in the result
  // (the last good image stays). Under progressive refinement (controls().progressive) the
  // frame is --progressive N passes (at least one) of Renderer::accumulate; stats() and
  // render_ms() are theirs together.
  FrameResult frame(int f, double dt, std::vector<std::pair<Key, bool>> presses, HeldInput held, bool rethrow);

  // OUT/frames.csv: frame, time, update ms, render ms, ms per stage, rays, Mrays/s, samples.
  void write_csv_header(std::ostream& out) const;
  void write_csv_row(std::ostream& out, int f, double t) const;

 private:
  void apply_setting(const std::string& name, const std::string& value);

  Options options_;
  std::unique_ptr<Demo> demo_;
  AnimatedScene scene_;
  std::unique_ptr<ClContexts> devices_;
  std::unique_ptr<Renderer> renderer_;
  Controls controls_;
  std::vector<ScriptEvent> script_;
  std::vector<float> image_;
  int image_w_ = 0, image_h_ = 0;
  RenderStats stats_;
  int passes_ = 1;  // accumulate() calls per frame under progressive refinement
  int samples_ = 0;
  double update_ms_ = 0.0, render_ms_ = 0.0;
  double time_ = 0.0;
};

}  // namespace zrak::demo
