// The demos' headless run (demos/common/app.h describes it): no window, no display needed.
#pragma once

#include <string>

#include "demos/common/options.h"

namespace zrak::demo {

// Renders --frames N (default 30), --dt S apart (default 1/30 s), into OUT/frame_NNNN.png and
// OUT/frames.csv, and prints the frame rate. Throws zrak::Error (a frame that fails stops it).
// With --progressive N each frame adds N passes to the image while nothing changes (a script
// that pauses the animation holds it still); it prints the samples of the last frame.
int run_headless(const Options& o, const std::string& demo_name);

}  // namespace zrak::demo
