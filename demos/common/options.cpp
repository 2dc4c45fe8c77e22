#include "demos/common/options.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "demos/common/input.h"
#include "host/core/check.h"
#include "host/core/image_size.h"

namespace zrak::demo {

std::optional<int> parse_options(int argc, char** argv, const std::string& demo_name, Options& o) {
  std::string footer = "\nControls (window; H shows them):\n";
  for (const ControlHelp& row : control_help()) {
    char line[160];
    std::snprintf(line, sizeof line, "  %-16s %s\n", row.keys, row.action);
    footer += line;
  }
  CLI::App app{"zrak-" + demo_name + " — an interactive zrak demo (a window, or --headless)"};
  app.footer(footer);
  app.add_option("--device", o.device,
                 "Device index or name substring, or several to share each frame: all, 0,1 (default: ZRAK_DEVICE, then "
                 "the first GPU)");
  app.add_option("--size", o.size, "Render size WxH (default: the demo's)");
  app.add_flag("--headless", o.headless, "No window: render --frames N to --out DIR");
  app.add_option("--frames", o.frames, "Frames to render (headless: default 30; window: quit after N)")
      ->check(CLI::Range(1, 10000000));
  app.add_option("--progressive", o.progressive,
                 "Progressive refinement: while nothing changes (camera, animation, lights, settings) each frame adds "
                 "N passes of its samples to the image so far; any change starts again. 0: off (default: 1 in the "
                 "window, 0 headless; pause the animation with Space, or a script's `key Space`, to hold it still)")
      ->check(CLI::Range(0, 65536));
  app.add_option("--out", o.out, "Directory for frames, frames.csv and screenshots (default out/" + demo_name + ")");
  app.add_option("--script", o.script, "Scripted input (format: demos/common/script.h)");
  app.add_option("--model", o.model, "robot: an MS3D or glTF character instead of RobotExpressive");
  app.add_option("--skinning", o.skinning,
                 "robot: how the skin follows the bones: smooth (linear blend skinning, its kd-tree rebuilt every "
                 "frame; the default) or rigid (each triangle carried by its heaviest bone)")
      ->check(CLI::IsMember({"rigid", "smooth"}));
  app.add_flag("--fps-log", o.fps_log, "Print the frame rate per frame (headless) or second (window; also OUT/frames.csv)");
  app.add_option("--dt", o.dt, "Seconds between frames (headless default 1/30; window default: real time)")
      ->check(CLI::Validator(
                  [](std::string& v) -> std::string {
                    char* end = nullptr;
                    const double dt = std::strtod(v.c_str(), &end);  // NaN passes CLI::Range
                    return end != v.c_str() && *end == '\0' && dt >= 1e-6 && dt <= 10.0
                               ? std::string()
                               : "must be a number of seconds in [1e-6, 10], not '" + v + "'";
                  },
                  "SECONDS"));
  app.add_option("--gl", o.gl, "Window OpenGL: auto (3.3 core, else 2.1), 3.3 or 2.1")
      ->check(CLI::IsMember({"auto", "3.3", "2.1"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (o.out.empty()) o.out = "out/" + demo_name;
  return std::nullopt;
}

void parse_size_option(const std::string& size, int& width, int& height) {
  if (!parse_image_size(size, width, height))
    throw Error("--size '" + size + "' is not WxH with sides 1.." + std::to_string(kMaxImageSide));
}

std::string frame_file(const std::string& dir, const char* stem, int frame) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%04d.png", stem, frame);
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace zrak::demo
