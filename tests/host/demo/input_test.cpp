// The demos' controls (demos/common/input.h) and scripts (script.h): keys to settings, the
// free camera moving by dt, point ↔ area lights, DemoInput from arrows / IJKL / numbers.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "demos/common/input.h"
#include "demos/common/script.h"
#include "host/core/check.h"

using namespace zrak;
using namespace zrak::demo;

namespace {

bool near(const Vec3& a, const Vec3& b, float eps = 1e-4f) { return glm::length(a - b) <= eps; }

Controls controls_at_origin() {
  Controls c;
  Camera cam;
  cam.position = Vec3(0.0f);
  cam.forward = Vec3(0.0f, 0.0f, -1.0f);
  c.camera = FreeCamera::from(cam);
  c.speed = 2.0f;
  return c;
}

}  // namespace

TEST_CASE("demo input: key names round-trip and symbols are keys", "[demo]") {
  for (int k = 1; k < kKeyCount; ++k) CHECK(key_from_name(key_name(Key(k))) == Key(k));
  CHECK(key_from_name("t") == Key::kT);
  CHECK(key_from_name("[") == Key::kLeftBracket);
  CHECK(key_from_name("=") == Key::kEqual);
  CHECK(key_from_name("esc") == Key::kEscape);
  CHECK(key_from_name("nope") == Key::kUnknown);
}

TEST_CASE("demo input: the free camera from a Camera and back", "[demo]") {
  Camera cam;
  cam.position = Vec3(1.0f, 2.0f, 3.0f);
  cam.forward = glm::normalize(Vec3(1.0f, -0.5f, -2.0f));
  cam.fov_y_degrees = 60.0f;
  const Camera back = FreeCamera::from(cam).camera();
  CHECK(near(back.position, cam.position));
  CHECK(near(back.forward, cam.forward));
  CHECK(std::abs(glm::dot(back.forward, back.up)) < 1e-5f);
  CHECK(back.up.y > 0.0f);
  CHECK(back.fov_y_degrees == 60.0f);
}

TEST_CASE("demo input: WASD/QE move by speed × dt, frame-rate independent", "[demo]") {
  Controls one = controls_at_origin(), many = controls_at_origin();
  HeldInput held;
  held.set(Key::kW, true);
  apply_held(held, 1.0, true, one);
  for (int i = 0; i < 10; ++i) apply_held(held, 0.1, true, many);
  CHECK(near(one.camera.position, Vec3(0.0f, 0.0f, -2.0f)));
  CHECK(near(many.camera.position, one.camera.position));

  Controls c = controls_at_origin();
  HeldInput strafe;
  strafe.set(Key::kD, true);
  strafe.set(Key::kE, true);
  apply_held(strafe, 0.5, true, c);
  CHECK(near(c.camera.position, Vec3(1.0f, 1.0f, 0.0f)));
  HeldInput back;
  back.set(Key::kS, true);
  back.set(Key::kA, true);
  back.set(Key::kQ, true);
  back.set(Key::kLeftShift, true);  // ×4
  apply_held(back, 0.25, true, c);
  CHECK(near(c.camera.position, Vec3(-1.0f, -1.0f, 2.0f)));

  Controls fixed = controls_at_origin();  // the demo's camera follows: the free camera stays
  apply_held(held, 1.0, false, fixed);
  CHECK(near(fixed.camera.position, Vec3(0.0f)));
}

TEST_CASE("demo input: mouse-look turns yaw and pitch, pitch clamped", "[demo]") {
  Controls c = controls_at_origin();
  c.look_radians_per_pixel = 0.01f;
  HeldInput h;
  h.mouse_dx = 157.0796f;  // π/2 to the right: looks down +x
  apply_held(h, 0.0, true, c);
  CHECK(near(c.camera.forward(), Vec3(1.0f, 0.0f, 0.0f), 1e-3f));
  HeldInput up;
  up.mouse_dy = -10000.0f;  // far up: stops short of straight up
  apply_held(up, 0.0, true, c);
  CHECK(c.camera.pitch == Approx(glm::radians(89.0f)));
  const Camera cam = c.camera.camera();
  CHECK(std::abs(glm::dot(cam.forward, cam.up)) < 1e-5f);
  HeldInput wheel;
  wheel.scroll = 2.0f;
  const float speed = c.speed;
  apply_held(wheel, 0.0, true, c);
  CHECK(c.speed == Approx(speed * 1.5625f));
}

TEST_CASE("demo input: keys change depth, samples, anti-aliasing and tiles within bounds", "[demo]") {
  Controls c;
  RenderSettings& s = c.settings;
  s.max_depth = 1;
  press_key(Key::kLeftBracket, false, c);
  press_key(Key::kLeftBracket, false, c);
  CHECK(s.max_depth == 0);
  press_key(Key::kRightBracket, false, c);
  CHECK(s.max_depth == 1);
  for (int i = 0; i < 40; ++i) press_key(Key::kRightBracket, false, c);
  CHECK(s.max_depth == kMaxDepth);

  s.area_light_samples = 16;
  press_key(Key::kEqual, false, c);
  CHECK(s.area_light_samples == 32);
  for (int i = 0; i < 10; ++i) press_key(Key::kMinus, false, c);
  CHECK(s.area_light_samples == 1);
  for (int i = 0; i < 20; ++i) press_key(Key::kEqual, false, c);
  CHECK(s.area_light_samples == kMaxAreaSamples);

  s.glossy_samples = 8;
  press_key(Key::kComma, false, c);
  CHECK(s.glossy_samples == 4);
  press_key(Key::kPeriod, false, c);
  press_key(Key::kPeriod, false, c);
  CHECK(s.glossy_samples == 16);

  s.samples_per_pixel = 1;
  press_key(Key::kX, false, c);
  CHECK(s.samples_per_pixel == 4);
  press_key(Key::kX, false, c);
  CHECK(s.samples_per_pixel == 1);

  s.tile_size = 64;
  std::vector<int> seen;
  for (int i = 0; i < 8; ++i) {
    press_key(Key::kTab, false, c);
    seen.push_back(s.tile_size);
  }
  CHECK(seen == std::vector<int>{128, 256, 512, 1024, 8, 16, 32, 64});
  press_key(Key::kTab, true, c);
  CHECK(s.tile_size == 32);
  s.tile_size = 8;
  press_key(Key::kTab, true, c);
  CHECK(s.tile_size == 1024);
  s.tile_size = 100;  // a size off the cycle goes to the next one on it
  press_key(Key::kTab, false, c);
  CHECK(s.tile_size == 128);
}

TEST_CASE("demo input: screenshot, help, quit, clips and cycling", "[demo]") {
  Controls c;
  CHECK(press_key(Key::kP, false, c).screenshot);
  CHECK(press_key(Key::kF12, false, c).screenshot);
  CHECK(!press_key(Key::kW, false, c).screenshot);
  CHECK(press_key(Key::kEscape, false, c).quit);
  press_key(Key::kH, false, c);
  CHECK(c.help);
  press_key(Key::kF1, false, c);
  CHECK(!c.help);

  press_key(Key::kC, false, c);
  CHECK(c.cycle_clips);
  CHECK(apply_held(HeldInput{}, 0.1, true, c).cycle_clips);
  CHECK(press_key(Key::k1, false, c).clip == 0);
  CHECK(!c.cycle_clips);  // a chosen clip stops the cycling
  CHECK(press_key(Key::k9, false, c).clip == 8);
  CHECK(press_key(Key::k0, false, c).clip == 9);
  CHECK(press_key(Key::kT, false, c).clip == -1);
  CHECK(apply_held(HeldInput{}, 0.1, true, c).clip == -1);
}

TEST_CASE("demo input: Space pauses the animation's clock, not the camera", "[demo]") {
  Controls c = controls_at_origin();
  press_key(Key::kSpace, false, c);
  CHECK(c.paused);
  HeldInput h;
  h.set(Key::kW, true);
  CHECK(apply_held(h, 0.5, true, c).dt == 0.0);
  CHECK(near(c.camera.position, Vec3(0.0f, 0.0f, -1.0f)));
  press_key(Key::kSpace, false, c);
  CHECK(apply_held(h, 0.5, true, c).dt == 0.5);
}

TEST_CASE("demo input: arrows drive, IJKL/UO move the light", "[demo]") {
  Controls c;
  c.light_speed = 3.0f;
  HeldInput h;
  CHECK(apply_held(h, 0.1, true, c).throttle == 0.0f);
  h.set(Key::kUp, true);
  h.set(Key::kLeft, true);
  DemoInput in = apply_held(h, 0.1, true, c);
  CHECK(in.dt == 0.1);
  CHECK(in.throttle == 1.0f);
  CHECK(in.steer == -1.0f);
  h = HeldInput{};
  h.set(Key::kDown, true);
  h.set(Key::kRight, true);
  in = apply_held(h, 0.1, true, c);
  CHECK(in.throttle == -1.0f);
  CHECK(in.steer == 1.0f);

  h = HeldInput{};
  h.set(Key::kL, true);
  h.set(Key::kU, true);
  h.set(Key::kI, true);
  CHECK(near(apply_held(h, 0.1, true, c).light_move, Vec3(3.0f, 3.0f, -3.0f)));
  h = HeldInput{};
  h.set(Key::kJ, true);
  h.set(Key::kO, true);
  h.set(Key::kK, true);
  CHECK(near(apply_held(h, 0.1, true, c).light_move, Vec3(-3.0f, -3.0f, 3.0f)));
}

TEST_CASE("demo input: T converts every light point <-> area", "[demo]") {
  Controls c;
  CHECK(c.light_mode == LightMode::kPoint);
  press_key(Key::kT, false, c);
  CHECK(c.light_mode == LightMode::kArea);
  press_key(Key::kT, false, c);
  CHECK(c.light_mode == LightMode::kPoint);

  std::vector<Light> lights(3);
  lights[0].position = Vec3(1.0f, 5.0f, 2.0f);  // a point light without edges
  lights[1].position = Vec3(0.0f, 4.0f, 0.0f);  // a point light with its own rectangle
  lights[1].edge_u = Vec3(2.0f, 0.0f, 0.0f);
  lights[1].edge_v = Vec3(0.0f, 0.0f, 3.0f);
  lights[1].samples = 9;
  lights[2].type = LightType::kRectangle;        // an area light
  lights[2].position = Vec3(0.0f, 3.0f, 0.0f);
  lights[2].edge_u = Vec3(0.0f, 0.0f, 1.0f);
  lights[2].edge_v = Vec3(1.0f, 0.0f, 0.0f);
  lights[2].samples = 4;
  CHECK(light_mode_of(lights) == LightMode::kArea);
  CHECK(light_mode_of({lights[0], lights[1]}) == LightMode::kPoint);

  const std::vector<Light> area = lights_for_mode(lights, LightMode::kArea, 0.5f, /*keep_samples=*/true);
  REQUIRE(area.size() == 3);
  for (const Light& l : area) CHECK(l.type == LightType::kRectangle);
  CHECK(near(area[0].position, lights[0].position));
  CHECK(near(area[0].edge_u, Vec3(0.5f, 0.0f, 0.0f)));
  CHECK(near(area[0].edge_v, Vec3(0.0f, 0.0f, 0.5f)));
  CHECK(glm::cross(area[0].edge_u, area[0].edge_v).y < 0.0f);  // lights what is below
  CHECK(area[0].samples == 0);                                  // RenderSettings' count
  CHECK(near(area[1].edge_u, lights[1].edge_u));
  CHECK(near(area[1].edge_v, lights[1].edge_v));
  CHECK(area[1].samples == 9);
  CHECK(area[2].samples == 4);
  const std::vector<Light> area_set = lights_for_mode(lights, LightMode::kArea, 0.5f, /*keep_samples=*/false);
  for (const Light& l : area_set) CHECK(l.samples == 0);

  const std::vector<Light> point = lights_for_mode(area, LightMode::kPoint, 0.5f, true);
  for (size_t i = 0; i < point.size(); ++i) {
    CHECK(point[i].type == LightType::kPoint);
    CHECK(point[i].samples == 1);
    CHECK(near(point[i].position, lights[i].position));
  }
  // And back: the converted point light keeps its edges.
  const std::vector<Light> again = lights_for_mode(point, LightMode::kArea, 0.5f, true);
  CHECK(near(again[2].edge_u, lights[2].edge_u));
  CHECK(again[2].type == LightType::kRectangle);

  Light sphere;
  sphere.type = LightType::kSphere;
  sphere.radius = 0.3f;
  sphere.position = Vec3(1.0f);
  CHECK(lights_for_mode({sphere}, LightMode::kArea, 1.0f, true)[0].type == LightType::kSphere);
  CHECK(lights_for_mode({sphere}, LightMode::kPoint, 1.0f, true)[0].type == LightType::kPoint);
}

TEST_CASE("demo script: events parse, bad lines name the file and line", "[demo]") {
  const std::vector<ScriptEvent> e = parse_script(
      "# a comment\n"
      "frame 29 screenshot\n"
      "\n"
      "frame 30 key T   # light type\n"
      "frame 31 shift\n"
      "frame 31 key Tab\n"
      "frame 2 hold W 10\n"
      "frame 3 mouse 4 -2.5\n"
      "frame 4 camera 1 2 3 0 0 0\n"
      "frame 5 set depth 2\n"
      "frame 5 set light area\n"
      "frame 59 quit\n",
      "s.txt");
  REQUIRE(e.size() == 10);
  CHECK(e[0].frame == 29);
  CHECK(e[0].kind == ScriptEvent::Kind::kScreenshot);
  CHECK(e[1].kind == ScriptEvent::Kind::kKey);
  CHECK(Key(e[1].key) == Key::kT);
  CHECK(e[1].line == 4);
  CHECK(e[2].kind == ScriptEvent::Kind::kShift);
  CHECK(Key(e[3].key) == Key::kTab);
  CHECK(e[4].kind == ScriptEvent::Kind::kHold);
  CHECK(e[4].frames == 10);
  CHECK(e[5].a.x == 4.0f);
  CHECK(e[5].a.y == -2.5f);
  CHECK(near(e[6].a, Vec3(1.0f, 2.0f, 3.0f)));
  CHECK(e[7].name == "depth");
  CHECK(e[7].value == "2");
  CHECK(e[8].value == "area");
  CHECK(e[9].kind == ScriptEvent::Kind::kQuit);

  const auto message = [](const std::string& text) {
    try {
      parse_script(text, "bad.txt");
    } catch (const InputError& err) {
      return std::string(err.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message("frame 1 key T\nframe x key T\n"), Catch::StartsWith("bad.txt:2: expected 'frame N <event>'"));
  CHECK_THAT(message("frame 1 key Nope\n"), Catch::Contains("bad.txt:1: unknown key 'Nope'"));
  CHECK_THAT(message("frame 1 jump\n"), Catch::Contains("unknown event 'jump'"));
  CHECK_THAT(message("frame 1 hold W 0\n"), Catch::Contains("frame count"));
  CHECK_THAT(message("frame 1 camera 1 2 3\n"), Catch::Contains("six numbers"));
  CHECK_THAT(message("frame 1 set depth lots\n"), Catch::Contains("takes a number"));
  CHECK_THAT(message("frame 1 set colour 3\n"), Catch::Contains("unknown setting 'colour'"));
  CHECK_THAT(message("frame 1 key T T\n"), Catch::Contains("unexpected 'T'"));
  CHECK_THAT(message("frame -1 quit\n"), Catch::Contains("N >= 0"));
}
