// The window's Dear ImGui overlay: the rendered frame letterboxed behind everything, the
// "zrak" panel (frame rate, rays, progressive refinement and its samples, ms per stage, the
// settings) and the key help (H).
#pragma once

#include <string>

#include "demos/common/session.h"

namespace zrak::demo {

// What the panel changes beyond the session's controls; the window acts on it.
struct PanelState {
  bool follow_window = false;  // render at the window's size × render_scale, not at --size
  float render_scale = 0.5f;
  bool screenshot = false, quit = false;  // its buttons, pressed (the window clears screenshot)
};

// The frame (an OpenGL texture of width × height) scaled to fit the window, centred.
void draw_letterboxed(unsigned int texture, int width, int height);

// The panel: the demo, the device, `gl_version`, `fps`, the last frame's stats and `error`
// when it failed; its settings write the session's controls and `p`.
void draw_panel(Session& s, const std::string& demo_name, const std::string& gl_version, PanelState& p,
                const std::string& error, double fps);

// The keys and what they do (control_help()), centred.
void draw_help();

}  // namespace zrak::demo
