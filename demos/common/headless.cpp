#include "demos/common/headless.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "demos/common/session.h"
#include "host/core/check.h"
#include "host/core/image_io.h"
#include "host/core/timing.h"

namespace zrak::demo {

int run_headless(const Options& o, const std::string& demo_name) {
  Session session(o, demo_name);
  const int frames = o.frames > 0 ? o.frames : 30;
  const double dt = o.dt > 0.0 ? o.dt : 1.0 / 30.0;
  std::filesystem::create_directories(o.out);
  const std::string csv_path = (std::filesystem::path(o.out) / "frames.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) throw Error(csv_path + ": cannot write");
  session.write_csv_header(csv);
  const RenderSettings& s = session.controls().settings;
  std::printf("zrak-%s: %s\n  device: %s\n  %d frames at %dx%d, %.4f s apart, into %s\n", demo_name.c_str(),
              session.demo().description().c_str(), session.device_summary().c_str(), frames, s.width,
              s.height, dt, o.out.c_str());
  if (session.controls().progressive)
    std::printf("  progressive refinement: %d pass%s of %d spp per frame, accumulated while nothing changes\n",
                std::max(1, o.progressive), o.progressive > 1 ? "es" : "", s.samples_per_pixel);
  std::fflush(stdout);
  double update_total = 0.0, render_total = 0.0;
  int done = 0;
  std::vector<size_t> device_rays(session.devices().size(), 0);  // camera rays per device, all frames
  const Clock::time_point start = Clock::now();
  for (int f = 0; f < frames; ++f) {
    const FrameResult r = session.frame(f, f == 0 ? 0.0 : dt, {}, HeldInput{}, /*rethrow=*/true);
    const double t = session.time();
    write_image(frame_file(o.out, "frame", f), session.image_width(), session.image_height(), session.image());
    if (r.screenshot)
      write_image(frame_file(o.out, "screenshot", f), session.image_width(), session.image_height(), session.image());
    session.write_csv_row(csv, f, t);
    update_total += session.update_ms();
    render_total += session.render_ms();
    for (size_t i = 0; i < device_rays.size() && i < session.stats().devices.size(); ++i)
      device_rays[i] += session.stats().devices[i].camera_rays;
    ++done;
    if (o.fps_log)
      std::printf("  frame %4d: update %.2f ms, render %.2f ms (%.2f FPS), %.2f Mrays/s, %d spp\n", f,
                  session.update_ms(), session.render_ms(),
                  1e3 / std::max(1e-6, session.update_ms() + session.render_ms()), session.mrays_per_s(),
                  session.samples());
    if (r.quit) break;
  }
  csv.close();
  if (!csv) throw Error(csv_path + ": cannot write");
  const double wall = ms_since(start);
  std::printf("  %d frames in %.2f s (with PNG writes): update %.2f ms + render %.2f ms per frame = %.2f FPS\n", done,
              wall / 1e3, update_total / done, render_total / done, 1e3 * done / std::max(1e-6, update_total + render_total));
  if (device_rays.size() > 1) {
    size_t all = 0;
    for (size_t n : device_rays) all += n;
    std::printf("  tiles:");
    for (size_t i = 0; i < device_rays.size(); ++i)
      std::printf("%s device %d %.1f%%", i ? "," : "", session.devices().get()[i]->device().index,
                  all > 0 ? 100.0 * static_cast<double>(device_rays[i]) / static_cast<double>(all) : 0.0);
    std::printf(" of the camera rays\n");
  }
  if (session.controls().progressive)
    std::printf("  progressive refinement: %d sample%s per pixel in the last frame\n", session.samples(),
                session.samples() == 1 ? "" : "s");
  std::printf("  wrote %s and %d frame_NNNN.png\n", csv_path.c_str(), done);
  return 0;
}

}  // namespace zrak::demo
