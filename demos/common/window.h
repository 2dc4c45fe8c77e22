// The demos' window run (demos/common/app.h describes it): GLFW + OpenGL + the ImGui panel.
#pragma once

#include <string>

#include "demos/common/options.h"

namespace zrak::demo {

// Opens the window (before the scene is built, so no display fails at once), then renders a
// frame per loop until the window closes, Esc, the script's quit or --frames N. A frame that
// throws is reported in the panel and the last good frame stays. Throws zrak::Error.
int run_window(const Options& o, const std::string& demo_name);

}  // namespace zrak::demo
