// The demo programs' command line (the options are listed in demos/common/app.h) and the
// small helpers the headless run and the window share: the render size, frame file names.
#pragma once

#include <optional>
#include <string>

namespace zrak::demo {

struct Options {
  std::string device, size, out, script, model, gl = "auto";
  std::string skinning = "smooth";  // robot: rigid parts or smooth (linear blend) skins
  bool headless = false, fps_log = false;
  int frames = 0;  // 0: headless 30, window until closed
  int progressive = -1;  // passes per frame of progressive refinement; 0: off; −1: window 1, headless 0
  double dt = 0.0; // 0: headless 1/30 s, window real time
};

// Parses argv into `o` (--out defaults to out/<demo>). Returns the exit code when the program
// should stop here (--help, a bad option: CLI11 has printed why), else nothing.
std::optional<int> parse_options(int argc, char** argv, const std::string& demo_name, Options& o);

// --size as width and height; throws zrak::Error when it is not WxH with sides 1..kMaxImageSide.
void parse_size_option(const std::string& size, int& width, int& height);

// DIR/STEM_NNNN.png for frame `frame`.
std::string frame_file(const std::string& dir, const char* stem, int frame);

}  // namespace zrak::demo
