// The demos' controls as a pure mapping (no window, no GL): key presses, held keys and mouse
// motion in, the free camera, the render settings, the light type and the DemoInput out. The
// window app (window.cpp, gl_window.cpp) turns GLFW events into these calls, the headless app and the script
// (script.h) do the same with scripted events, and tests/host/demo/input_test.cpp checks it.
//
//   key            action
//   W A S D        fly forward / left / back / right (free camera; Shift: ×4)
//   Q E            fly down / up (world y)
//   mouse drag     look around (yaw / pitch; either button, outside the panel)
//   mouse wheel    camera speed ×1.25 / ÷1.25
//   T              light type: every light point ↔ area (rectangle)
//   [ ]            max depth − / +
//   - =            area-light (soft-shadow) samples ÷2 / ×2
//   , .            glossy samples ÷2 / ×2
//   X              anti-aliasing on/off (1 ↔ 4 samples per pixel)
//   Tab            tile size: next of 8 16 32 64 128 256 512 1024 (Shift+Tab: previous)
//   P  F12         screenshot (PNG)
//   H  F1          help overlay
//   Space          pause / resume the animation (the camera still flies)
//   Esc            quit
//   arrows         driving: Up/Down throttle +1/−1, Left/Right steer −1/+1
//   I K J L U O    terrain: move the light −z / +z / −x / +x / +y / −y
//   1 … 9 0        robot: play clip 0 … 8, 9 (stops cycling)
//   C              robot: cycle every clip in turn on/off
#pragma once

#include <array>
#include <string>
#include <vector>

#include "demos/common/demo.h"
#include "host/scene/scene.h"

namespace zrak::demo {

enum class Key : int {
  kUnknown = 0,
  kW, kA, kS, kD, kQ, kE,
  kI, kJ, kK, kL, kU, kO,
  kC, kT, kX, kH, kP,
  kLeftBracket, kRightBracket, kMinus, kEqual, kComma, kPeriod,
  kTab, kEscape, kF1, kF12,
  kUp, kDown, kLeft, kRight,
  kLeftShift, kRightShift, kSpace,
  k0, k1, k2, k3, k4, k5, k6, k7, k8, k9,
  kCount
};
constexpr int kKeyCount = static_cast<int>(Key::kCount);

// "W", "LeftBracket", "F12", "Up", "0", …; key_from_name is case-insensitive and also takes
// the characters themselves ("[", "]", "-", "=", ",", ".") and "Esc"; kUnknown when unknown.
const char* key_name(Key key);
Key key_from_name(const std::string& name);

// Anti-aliasing: 1 sample per pixel off, this many on.
constexpr int kAntiAliasSpp = 4;
// The tile sizes Tab cycles through.
constexpr std::array<int, 8> kTileSizes{8, 16, 32, 64, 128, 256, 512, 1024};
constexpr int kMaxDepth = 16, kMaxAreaSamples = 1024, kMaxGlossySamples = 256;

enum class LightMode { kPoint, kArea };

// A flying camera: position, yaw about +y (0 looks down −z, positive turns right) and pitch
// (positive looks up, within ±89°).
struct FreeCamera {
  Vec3 position{0.0f};
  float yaw = 0.0f, pitch = 0.0f;  // radians
  float fov_y_degrees = 45.0f;

  static FreeCamera from(const Camera& camera);
  Vec3 forward() const;
  Vec3 right() const;  // horizontal
  Camera camera() const;
  void look_at(const Vec3& eye, const Vec3& target);
};

// Everything the controls change (the app owns one).
struct Controls {
  FreeCamera camera;
  float speed = 1.0f;               // world units per second (W/S/A/D/Q/E)
  float look_radians_per_pixel = 0.004f;
  float light_speed = 1.0f;         // DemoInput::light_move length, world units per second
  LightMode light_mode = LightMode::kPoint;
  float area_light_size = 1.0f;     // edge of the square a point light becomes (no edges of its own)
  bool lights_keep_samples = false; // false: every area light takes settings.area_light_samples
  bool help = false;
  bool cycle_clips = false;
  bool paused = false;              // the animation's clock stands still (DemoInput::dt 0)
  bool progressive = false;         // progressive refinement (Session::frame, Renderer::accumulate)
  RenderSettings settings;
};

// What a press asks of the app beyond Controls.
struct KeyActions {
  bool quit = false;
  bool screenshot = false;
  int clip = -1;  // ≥ 0: a number key chose this clip (this frame only)
};

// One key press (its first frame; the app ignores auto-repeat). `shift`: Shift is held.
KeyActions press_key(Key key, bool shift, Controls& controls);

// What is held this frame.
struct HeldInput {
  std::array<bool, kKeyCount> down{};
  float mouse_dx = 0.0f, mouse_dy = 0.0f;  // pixels moved while looking (screen: +y down)
  float scroll = 0.0f;                     // wheel steps
  bool is_down(Key k) const { return down[static_cast<int>(k)]; }
  void set(Key k, bool d) { down[static_cast<int>(k)] = d; }
};

// Held keys and mouse over `dt` seconds: moves and turns the free camera (when
// `move_camera`: the demo's camera does not follow something), changes the speed by the
// wheel, and returns the DemoInput (dt, 0 while paused; throttle, steer, light_move,
// cycle_clips; clip −1).
DemoInput apply_held(const HeldInput& held, double dt, bool move_camera, Controls& controls);

// The scene's lights as `mode` has them. kPoint: every light a point light at its position
// (a rectangle, sphere or disk light's centre), keeping its edges for the way back. kArea: a
// point light becomes a rectangle at its position with its own edge_u/edge_v when it has
// them, else a square of side `area_size` facing down (−y); area lights stay as they are.
// With keep_samples false every area light's samples become 0 (RenderSettings::
// area_light_samples); with true a light keeps its own count (a point light's when above 1).
std::vector<Light> lights_for_mode(const std::vector<Light>& lights, LightMode mode, float area_size,
                                   bool keep_samples);
// kArea when any light is an area light, else kPoint.
LightMode light_mode_of(const std::vector<Light>& lights);

// The controls table above, as (keys, action) rows: the help overlay and --help show it.
struct ControlHelp {
  const char* keys;
  const char* action;
};
const std::vector<ControlHelp>& control_help();

// "point" / "area".
const char* light_mode_name(LightMode mode);

}  // namespace zrak::demo
