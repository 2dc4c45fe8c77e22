#include "demos/common/input.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <glm/gtc/constants.hpp>

namespace zrak::demo {

namespace {

struct KeyNameEntry {
  Key key;
  const char* name;
};

constexpr KeyNameEntry kKeyNames[] = {
    {Key::kW, "W"}, {Key::kA, "A"}, {Key::kS, "S"}, {Key::kD, "D"}, {Key::kQ, "Q"}, {Key::kE, "E"},
    {Key::kI, "I"}, {Key::kJ, "J"}, {Key::kK, "K"}, {Key::kL, "L"}, {Key::kU, "U"}, {Key::kO, "O"},
    {Key::kC, "C"}, {Key::kT, "T"}, {Key::kX, "X"}, {Key::kH, "H"}, {Key::kP, "P"},
    {Key::kLeftBracket, "LeftBracket"}, {Key::kRightBracket, "RightBracket"}, {Key::kMinus, "Minus"},
    {Key::kEqual, "Equal"}, {Key::kComma, "Comma"}, {Key::kPeriod, "Period"},
    {Key::kTab, "Tab"}, {Key::kEscape, "Escape"}, {Key::kF1, "F1"}, {Key::kF12, "F12"},
    {Key::kUp, "Up"}, {Key::kDown, "Down"}, {Key::kLeft, "Left"}, {Key::kRight, "Right"},
    {Key::kLeftShift, "LeftShift"}, {Key::kRightShift, "RightShift"}, {Key::kSpace, "Space"},
    {Key::k0, "0"}, {Key::k1, "1"}, {Key::k2, "2"}, {Key::k3, "3"}, {Key::k4, "4"},
    {Key::k5, "5"}, {Key::k6, "6"}, {Key::k7, "7"}, {Key::k8, "8"}, {Key::k9, "9"},
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

constexpr float kMaxPitch = glm::radians(89.0f);

}  // namespace

const char* key_name(Key key) {
  for (const KeyNameEntry& e : kKeyNames)
    if (e.key == key) return e.name;
  return "Unknown";
}

Key key_from_name(const std::string& name) {
  static const KeyNameEntry kSymbols[] = {{Key::kLeftBracket, "["}, {Key::kRightBracket, "]"},
                                          {Key::kMinus, "-"},       {Key::kEqual, "="},
                                          {Key::kComma, ","},       {Key::kPeriod, "."},
                                          {Key::kEscape, "Esc"},    {Key::kLeftShift, "Shift"}};
  for (const KeyNameEntry& e : kSymbols)
    if (lower(name) == lower(e.name)) return e.key;
  for (const KeyNameEntry& e : kKeyNames)
    if (lower(name) == lower(e.name)) return e.key;
  return Key::kUnknown;
}

const std::vector<ControlHelp>& control_help() {
  static const std::vector<ControlHelp> rows = {
      {"W A S D", "fly forward / left / back / right (Shift: x4)"},
      {"Q E", "fly down / up"},
      {"mouse drag", "look around"},
      {"mouse wheel", "camera speed x1.25 / /1.25"},
      {"T", "light type: point <-> area"},
      {"[ ]", "max depth - / +"},
      {"- =", "area-light samples /2 / x2"},
      {", .", "glossy samples /2 / x2"},
      {"X", "anti-aliasing on/off (1 <-> 4 spp)"},
      {"Tab / Shift+Tab", "tile size: next / previous (8 ... 1024)"},
      {"P  F12", "screenshot (PNG)"},
      {"H  F1", "this help"},
      {"Space", "pause / resume the animation"},
      {"Esc", "quit"},
      {"arrows", "driving: throttle / steer"},
      {"I K J L U O", "terrain: move the light -z +z -x +x +y -y"},
      {"1 ... 9 0", "robot: play clip 0 ... 9"},
      {"C", "robot: cycle every clip on/off"},
  };
  return rows;
}

const char* light_mode_name(LightMode mode) { return mode == LightMode::kPoint ? "point" : "area"; }

// --- Free camera ---------------------------------------------------------------------------

FreeCamera FreeCamera::from(const Camera& camera) {
  FreeCamera c;
  c.position = camera.position;
  c.fov_y_degrees = camera.fov_y_degrees;
  const Vec3 f = glm::normalize(camera.forward);
  c.pitch = std::clamp(std::asin(std::clamp(f.y, -1.0f, 1.0f)), -kMaxPitch, kMaxPitch);
  c.yaw = std::atan2(f.x, -f.z);
  return c;
}

Vec3 FreeCamera::forward() const {
  return Vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch), -std::cos(pitch) * std::cos(yaw));
}

Vec3 FreeCamera::right() const { return Vec3(std::cos(yaw), 0.0f, std::sin(yaw)); }

Camera FreeCamera::camera() const {
  Camera c;
  c.position = position;
  c.forward = glm::normalize(forward());
  c.up = glm::normalize(glm::cross(right(), c.forward));
  c.fov_y_degrees = fov_y_degrees;
  return c;
}

void FreeCamera::look_at(const Vec3& eye, const Vec3& target) {
  Camera c;
  c.position = eye;
  const Vec3 d = target - eye;
  c.forward = glm::length(d) > 0.0f ? glm::normalize(d) : forward();
  c.fov_y_degrees = fov_y_degrees;
  *this = from(c);
}

// --- Keys ----------------------------------------------------------------------------------

KeyActions press_key(Key key, bool shift, Controls& c) {
  KeyActions a;
  RenderSettings& s = c.settings;
  switch (key) {
    case Key::kT: c.light_mode = c.light_mode == LightMode::kPoint ? LightMode::kArea : LightMode::kPoint; break;
    case Key::kLeftBracket: s.max_depth = std::max(0, s.max_depth - 1); break;
    case Key::kRightBracket: s.max_depth = std::min(kMaxDepth, s.max_depth + 1); break;
    case Key::kMinus: s.area_light_samples = std::max(1, s.area_light_samples / 2); break;
    case Key::kEqual: s.area_light_samples = std::min(kMaxAreaSamples, std::max(1, s.area_light_samples * 2)); break;
    case Key::kComma: s.glossy_samples = std::max(1, s.glossy_samples / 2); break;
    case Key::kPeriod: s.glossy_samples = std::min(kMaxGlossySamples, std::max(1, s.glossy_samples * 2)); break;
    case Key::kX: s.samples_per_pixel = s.samples_per_pixel > 1 ? 1 : kAntiAliasSpp; break;
    case Key::kTab: {
      const int n = static_cast<int>(kTileSizes.size());
      if (!shift) {  // the next size above the current one, wrapping
        int next = kTileSizes[0];
        for (int i = 0; i < n; ++i)
          if (kTileSizes[i] > s.tile_size) { next = kTileSizes[i]; break; }
        s.tile_size = next;
      } else {  // the next size below, wrapping
        int prev = kTileSizes[n - 1];
        for (int i = n - 1; i >= 0; --i)
          if (kTileSizes[i] < s.tile_size) { prev = kTileSizes[i]; break; }
        s.tile_size = prev;
      }
      break;
    }
    case Key::kP:
    case Key::kF12: a.screenshot = true; break;
    case Key::kH:
    case Key::kF1: c.help = !c.help; break;
    case Key::kEscape: a.quit = true; break;
    case Key::kSpace: c.paused = !c.paused; break;
    case Key::kC: c.cycle_clips = !c.cycle_clips; break;
    case Key::k1: case Key::k2: case Key::k3: case Key::k4: case Key::k5:
    case Key::k6: case Key::k7: case Key::k8: case Key::k9:
      a.clip = static_cast<int>(key) - static_cast<int>(Key::k1);
      c.cycle_clips = false;
      break;
    case Key::k0:
      a.clip = 9;
      c.cycle_clips = false;
      break;
    default: break;
  }
  return a;
}

// --- Held keys and the mouse ---------------------------------------------------------------

DemoInput apply_held(const HeldInput& h, double dt, bool move_camera, Controls& c) {
  DemoInput in;
  in.dt = c.paused ? 0.0 : dt;
  in.cycle_clips = c.cycle_clips;
  const auto axis = [&](Key plus, Key minus) {
    return (h.is_down(plus) ? 1.0f : 0.0f) - (h.is_down(minus) ? 1.0f : 0.0f);
  };
  in.throttle = axis(Key::kUp, Key::kDown);
  in.steer = axis(Key::kRight, Key::kLeft);
  in.light_move = c.light_speed * Vec3(axis(Key::kL, Key::kJ), axis(Key::kU, Key::kO), axis(Key::kK, Key::kI));

  if (h.scroll != 0.0f) c.speed = std::clamp(c.speed * std::pow(1.25f, h.scroll), 1e-4f, 1e6f);
  if (move_camera) {
    FreeCamera& cam = c.camera;
    cam.yaw += h.mouse_dx * c.look_radians_per_pixel;
    cam.yaw = std::remainder(cam.yaw, glm::two_pi<float>());
    cam.pitch = std::clamp(cam.pitch - h.mouse_dy * c.look_radians_per_pixel, -kMaxPitch, kMaxPitch);
    const bool fast = h.is_down(Key::kLeftShift) || h.is_down(Key::kRightShift);
    const float step = c.speed * (fast ? 4.0f : 1.0f) * static_cast<float>(dt);
    const Vec3 move = axis(Key::kW, Key::kS) * cam.forward() + axis(Key::kD, Key::kA) * cam.right() +
                      axis(Key::kE, Key::kQ) * Vec3(0.0f, 1.0f, 0.0f);
    cam.position += step * move;
  }
  return in;
}

// --- Lights --------------------------------------------------------------------------------

std::vector<Light> lights_for_mode(const std::vector<Light>& lights, LightMode mode, float area_size,
                                   bool keep_samples) {
  std::vector<Light> out = lights;
  for (Light& l : out) {
    if (mode == LightMode::kPoint) {
      l.type = LightType::kPoint;  // position is already the centre of every area light
      l.samples = 1;
      continue;
    }
    if (l.type == LightType::kPoint) {
      l.type = LightType::kRectangle;
      const bool has_edges = glm::length(glm::cross(l.edge_u, l.edge_v)) > 0.0f;
      if (!has_edges) {
        l.edge_u = Vec3(area_size, 0.0f, 0.0f);  // edge_u × edge_v = −y: it lights what is below
        l.edge_v = Vec3(0.0f, 0.0f, area_size);
      }
      l.samples = keep_samples && l.samples > 1 ? l.samples : 0;
    } else if (!keep_samples) {
      l.samples = 0;
    }
  }
  return out;
}

LightMode light_mode_of(const std::vector<Light>& lights) {
  for (const Light& l : lights)
    if (l.type != LightType::kPoint) return LightMode::kArea;
  return LightMode::kPoint;
}

}  // namespace zrak::demo
