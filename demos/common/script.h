// Scripted input for the demos (--script FILE), in the window and headless alike: a text
// file, one event per line, applied at the start of its frame (frames count from 0) before
// the demo's update; `#` starts a comment, blank lines are skipped.
//
//   frame N key NAME              press NAME once (as the keyboard would: "T", "X", "Tab", "Space",
//                                 "LeftBracket" or "[", "F12", "Up", "1", …; see input.h)
//   frame N hold NAME M           hold NAME down for M frames (N … N+M−1): W/A/S/D, arrows, …
//   frame N shift                 the next `key` on this frame is pressed with Shift (Shift+Tab)
//   frame N mouse DX DY           mouse-look by DX, DY pixels
//   frame N camera PX PY PZ TX TY TZ   put the free camera at P looking at T
//   frame N set NAME VALUE        a setting: spp, depth, area_samples, glossy_samples, tile,
//                                 light (point|area), speed, seed
//   frame N screenshot            write the rendered frame to OUT/screenshot_NNNN.png (in a
//                                 window also the window's pixels to OUT/window_NNNN.png)
//   frame N quit                  stop after frame N
//
// Example (tests/cli/demo_window_test.sh):
//   frame 20 key Space            # pause the animation: only the light type changes below
//   frame 29 screenshot
//   frame 30 key T
//   frame 59 screenshot
#pragma once

#include <string>
#include <vector>

#include "host/core/math.h"

namespace zrak::demo {

struct ScriptEvent {
  enum class Kind { kKey, kHold, kShift, kMouse, kCamera, kSet, kScreenshot, kQuit };
  int frame = 0;
  Kind kind = Kind::kKey;
  int key = 0;            // kKey, kHold: a Key (input.h) as int
  int frames = 1;         // kHold
  Vec3 a{0.0f}, b{0.0f};  // kMouse: a.xy; kCamera: position a, target b
  std::string name;       // kSet
  std::string value;      // kSet
  int line = 0;
};

// Throws zrak::InputError naming the file and line of the first bad line.
std::vector<ScriptEvent> parse_script(const std::string& text, const std::string& path);
std::vector<ScriptEvent> load_script(const std::string& path);

}  // namespace zrak::demo
