// The three demos (demos/common/demo.h) rendered headless on the device: real pictures,
// triangle counts near the targets, and what each must show (the terrain's glass
// ball, the car's spinning wheels, the robot's clips).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "demos/common/demo.h"
#include "demos/scenes/procedural.h"
#include "host/core/check.h"
#include "host/core/image_io.h"
#include "host/accel/ray_sets.h"
#include "host/render/renderer.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/test_meshes.h"

using namespace zrak;
using namespace zrak::demo;

namespace {

constexpr int kW = 64, kH = 48;
constexpr int kFrames = 30;
constexpr double kFps = 30.0;

RenderSettings small(const Scene& s) {
  RenderSettings r = s.settings;
  r.width = kW;
  r.height = kH;
  return r;
}

std::vector<float> render_frame(Renderer& renderer, AnimatedScene& a) {
  renderer.set_instances(a.scene.instances);
  renderer.set_camera(a.scene.camera);
  renderer.set_lights(a.scene.lights);
  return renderer.render(small(a.scene));
}

// A real picture: finite, many distinct values, most of it lit (not background or black).
void check_picture(const std::vector<float>& rgb, const Vec3& background) {
  std::vector<float> values;
  size_t lit = 0;
  for (size_t i = 0; i < rgb.size(); i += 3) {
    REQUIRE(std::isfinite(rgb[i] + rgb[i + 1] + rgb[i + 2]));
    values.push_back(rgb[i] + rgb[i + 1] + rgb[i + 2]);
    const Vec3 c(rgb[i], rgb[i + 1], rgb[i + 2]);
    if (glm::length(c - background) > 1e-3f && c.x + c.y + c.z > 0.03f) ++lit;
  }
  std::sort(values.begin(), values.end());
  CHECK(std::unique(values.begin(), values.end()) - values.begin() > 500);
  CHECK(lit > values.size() / 2);
}

double mean_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d += std::fabs(a[i] - b[i]);
  return d / a.size();
}

// Mean absolute difference over a (2r+1)² pixel window around (cx, cy), clipped to the image.
double window_difference(const std::vector<float>& a, const std::vector<float>& b, int cx, int cy, int r) {
  double d = 0.0;
  int n = 0;
  for (int y = std::max(0, cy - r); y <= std::min(kH - 1, cy + r); ++y)
    for (int x = std::max(0, cx - r); x <= std::min(kW - 1, cx + r); ++x)
      for (int c = 0; c < 3; ++c, ++n) d += std::fabs(a[(size_t(y) * kW + x) * 3 + c] - b[(size_t(y) * kW + x) * 3 + c]);
  return n ? d / n : 0.0;
}

// Where a world point lands in a kW × kH image of `camera` (pixel coordinates, x right, y down).
glm::vec2 project(const Camera& camera, const Vec3& p) {
  const PinholeCamera c = pinhole_from(camera, kW, kH);
  const Vec3 d = p - c.eye;
  const float z = glm::dot(d, c.forward);
  const float sx = glm::dot(d, c.right) / (glm::dot(c.right, c.right) * z);
  const float sy = glm::dot(d, c.up) / (glm::dot(c.up, c.up) * z);
  return {0.5f * (sx + 1.0f) * kW - 0.5f, 0.5f * (1.0f - sy) * kH - 0.5f};
}

bool inside(const glm::vec2& p) { return p.x >= 0 && p.y >= 0 && p.x < kW && p.y < kH; }

// Runs kFrames headless frames at 30 fps with `input`; checks each is a real picture and
// returns them.
std::vector<std::vector<float>> run_frames(Demo& demo, AnimatedScene& a, Renderer& renderer, DemoInput input) {
  std::vector<std::vector<float>> frames;
  input.dt = 1.0 / kFps;
  for (int f = 0; f < kFrames; ++f) {
    demo.update(f / kFps, input, a);
    frames.push_back(render_frame(renderer, a));
  }
  for (int f : {0, kFrames / 2, kFrames - 1}) {
    CAPTURE(f);
    check_picture(frames[f], a.scene.settings.background);
  }
  return frames;
}

void report(const char* name, const Scene& s) {
  const SceneCounts c = count_scene(s);
  std::printf("demo %s: %zu triangles drawn (%zu stored), %zu spheres, %zu instances of %zu sub-scenes\n", name,
              c.triangles, c.unique_triangles, c.spheres, c.instances, c.sub_scenes);
}

}  // namespace

TEST_CASE("demos: make_demo knows the three demos and names them for an unknown one", "[cl]") {
  CHECK(demo_names() == std::vector<std::string>{"terrain", "driving", "robot"});
  for (const std::string& n : demo_names()) CHECK(make_demo(n)->name() == n);
  try {
    make_demo("flight");
    FAIL("no error for an unknown demo");
  } catch (const Error& e) {
    const std::string what = e.what();
    CHECK(what.find("flight") != std::string::npos);
    for (const std::string& n : demo_names()) CHECK(what.find(n) != std::string::npos);
  }
}

TEST_CASE("demos: terrain renders, moves, and its glass ball shows", "[cl]") {
  std::unique_ptr<Demo> demo = make_demo("terrain");
  CHECK_FALSE(demo->camera_follows());
  AnimatedScene a = demo->build();
  report("terrain", a.scene);
  const SceneCounts counts = count_scene(a.scene);
  CHECK(counts.triangles > 9000);
  CHECK(counts.triangles < 12000);
  CHECK(a.scene.settings.max_depth == 3);
  CHECK(a.scene.settings.width == 512);
  REQUIRE(a.scene.lights.size() == 1);
  CHECK(a.scene.lights[0].type == LightType::kPoint);

  Renderer renderer(test_cl_context(), a.scene);
  const std::vector<std::vector<float>> frames = run_frames(*demo, a, renderer, DemoInput{});
  CHECK(mean_difference(frames[0], frames[kFrames - 1]) > 1e-3);  // the helix turns, the ball bobs

  // The same frame with the ball moved far out of sight differs around the ball.
  demo->update(0.5, DemoInput{}, a);
  const std::vector<float> with_ball = render_frame(renderer, a);
  const size_t ball = find_instance(a.scene, "ball");
  const Vec3 ball_at(a.scene.instances[ball].world_from_object[3]);
  a.scene.instances[ball].world_from_object[3] = glm::vec4(0.0f, -1000.0f, 0.0f, 1.0f);
  const std::vector<float> without_ball = render_frame(renderer, a);
  const glm::vec2 px = project(a.scene.camera, ball_at);
  REQUIRE(inside(px));
  CHECK(window_difference(with_ball, without_ball, int(px.x), int(px.y), 2) > 0.02);

  // The light moves with the input, by speed × time.
  DemoInput move;
  move.light_move = Vec3(2.0f, 0.0f, 0.0f);
  const Vec3 before = a.scene.lights[0].position;
  demo->update(1.0, move, a);
  CHECK(a.scene.lights[0].position.x == Approx(before.x + 1.0f).margin(1e-4));
}

TEST_CASE("demos: driving renders, the car drives and its wheels spin", "[cl]") {
  std::unique_ptr<Demo> demo = make_demo("driving");
  CHECK(demo->camera_follows());
  AnimatedScene a = demo->build();
  report("driving", a.scene);
  const SceneCounts counts = count_scene(a.scene);
  CHECK(counts.triangles > 16000);
  CHECK(counts.triangles < 24000);
  // The body's blue-tinted mesh (the windows) is glass.
  bool glass = false;
  for (const Material& m : a.scene.materials) glass |= m.name == "car glass" && m.kt.constant.x > 0.5f;
  CHECK(glass);
  const size_t body = find_instance(a.scene, "car_body");
  const size_t wheel = find_instance(a.scene, "wheel_rear_left");
  for (const char* w : {"wheel_front_left", "wheel_front_right", "wheel_rear_left", "wheel_rear_right"})
    CHECK(a.scene.instances[find_instance(a.scene, w)].sub_scene == a.scene.instances[wheel].sub_scene);

  Renderer renderer(test_cl_context(), a.scene);
  const Vec3 start(a.scene.instances[body].world_from_object[3]);
  const std::vector<std::vector<float>> frames = run_frames(*demo, a, renderer, DemoInput{});
  const Vec3 end(a.scene.instances[body].world_from_object[3]);
  CHECK(glm::length(end - start) > 1.0f);  // with no input it still drives (≈ 4 m/s)

  // The follow camera sees the car from behind, its wheels a few pixels wide: look at the
  // rear left wheel from beside the car instead (moving with it), so its region is the
  // wheel; it turns between frames. Where the wheel lands is the projection of its instance.
  auto side_view = [&]() {
    const glm::mat4& w = a.scene.instances[wheel].world_from_object;
    const Vec3 left = -glm::normalize(Vec3(a.scene.instances[body].world_from_object[2]));  // the car's −z
    const Vec3 hub(w[3]);
    a.scene.camera = look_at(hub + 2.2f * left + Vec3(0.0f, 0.4f, 0.0f), hub, 40.0f);
    return project(a.scene.camera, hub);
  };
  demo->update(0.5, DemoInput{}, a);
  const glm::vec2 p0 = side_view();
  const std::vector<float> a0 = render_frame(renderer, a);
  demo->update(0.5 + 1.0 / kFps, DemoInput{}, a);
  const glm::vec2 p1 = side_view();
  const std::vector<float> a1 = render_frame(renderer, a);
  REQUIRE(inside(p0));
  CHECK(glm::length(p1 - p0) < 1.0f);
  // 0.0093 turning; 0.0012 had the wheel moved without turning (measured): 0.005 between.
  // (0.011 before mip-maps: the minified ground texture, now filtered, had more contrast
  // where the turning wheel covers and uncovers it; the wheel itself has no texture.)
  CHECK(window_difference(a0, a1, int(p0.x + 0.5f), int(p0.y + 0.5f), 8) > 0.005);
  // Standing still (the car at the same place, the same time), the wheel region is the same.
  demo->update(0.5, DemoInput{}, a);
  side_view();
  CHECK(window_difference(a0, render_frame(renderer, a), int(p0.x + 0.5f), int(p0.y + 0.5f), 8) == 0.0);

  // Steering turns the front wheels against the body; the rear ones stay straight.
  DemoInput steer;
  steer.steer = 1.0f;
  demo->update(0.0, DemoInput{}, a);
  demo->update(0.5, steer, a);
  const Vec3 body_z = glm::normalize(Vec3(a.scene.instances[body].world_from_object[2]));
  const Vec3 front_z = glm::normalize(Vec3(a.scene.instances[find_instance(a.scene, "wheel_front_left")].world_from_object[2]));
  const Vec3 rear_z = glm::normalize(Vec3(a.scene.instances[wheel].world_from_object[2]));
  CHECK(std::fabs(glm::dot(body_z, front_z)) < std::cos(0.3f));
  CHECK(std::fabs(glm::dot(body_z, rear_z)) > 0.999f);

  // Frame-rate independence: the same time reached in fewer, longer steps lands the car at
  // (about) the same place, and the same t again gives the same frame.
  demo->update(0.0, DemoInput{}, a);
  demo->update(1.0, DemoInput{}, a);
  const Vec3 coarse(a.scene.instances[body].world_from_object[3]);
  demo->update(0.0, DemoInput{}, a);
  for (int f = 1; f <= 60; ++f) demo->update(f / 60.0, DemoInput{}, a);
  const Vec3 fine(a.scene.instances[body].world_from_object[3]);
  CHECK(glm::length(coarse - fine) < 1e-3f);

  // Throttle drives it faster than cruising.
  DemoInput go;
  go.throttle = 1.0f;
  demo->update(0.0, DemoInput{}, a);
  for (int f = 1; f <= 30; ++f) demo->update(f / 30.0, go, a);
  const Vec3 fast(a.scene.instances[body].world_from_object[3]);
  CHECK(glm::length(fast - start) > glm::length(coarse - start) + 1.0f);
}

TEST_CASE("demos: robot renders, its balls orbit, and the clip changes its pose", "[cl]") {
  std::unique_ptr<Demo> demo = make_demo("robot");
  AnimatedScene a = demo->build();
  report("robot", a.scene);
  const SceneCounts counts = count_scene(a.scene);
  CHECK(counts.triangles > 34000);
  CHECK(counts.triangles < 46000);
  REQUIRE(a.characters.size() == 1);
  REQUIRE(a.characters[0].character.clips.size() == 14);

  Renderer renderer(test_cl_context(), a.scene);
  const std::vector<std::vector<float>> frames = run_frames(*demo, a, renderer, DemoInput{});
  CHECK(mean_difference(frames[0], frames[kFrames - 1]) > 1e-3);

  DemoInput idle, wave;
  idle.clip = 2;   // RobotExpressive's clips are sorted by name: 2 = Idle … 12 = Wave
  wave.clip = 12;
  demo->update(0.8, idle, a);
  const std::vector<float> a_idle = render_frame(renderer, a);
  CHECK(a.characters[0].character.playing() == 2);
  demo->update(0.8, wave, a);
  const std::vector<float> a_wave = render_frame(renderer, a);
  CHECK(a.characters[0].character.playing() == 12);
  // The robot stands in the middle of the image: compare its region (the balls move with t
  // only, so they are where they were).
  const glm::vec2 c = project(a.scene.camera, Vec3(0.0f, 1.5f, 0.0f));
  REQUIRE(inside(c));
  CHECK(window_difference(a_idle, a_wave, int(c.x), int(c.y), 10) > 0.005);

  DemoInput cycle;
  cycle.cycle_clips = true;
  demo->update(1.0, cycle, a);
  CHECK(a.characters[0].character.cycling());

  // Another character in the robot's place, scaled to the same height.
  std::unique_ptr<Demo> dwarf = make_demo("robot", test::source_path("scenes/characters/dwarf/dwarf1.ms3d"));
  AnimatedScene d = dwarf->build();
  report("robot (dwarf)", d.scene);
  REQUIRE(d.characters.size() == 1);
  Bounds3 dwarf_bounds;
  const PlacedCharacter& pc = d.characters[0];
  for (size_t p = 0; p < pc.part_node.size(); ++p) {
    const Instance& in = d.scene.instances[pc.first_instance + p];
    dwarf_bounds.extend(mesh_bounds(d.scene.sub_scenes[in.sub_scene].meshes, in.world_from_object));
  }
  if (pc.skin_sub_scene >= 0)  // smooth skinning (the default): the skin
    dwarf_bounds.extend(mesh_bounds(d.scene.sub_scenes[static_cast<size_t>(pc.skin_sub_scene)].meshes,
                                    d.scene.instances[pc.skin_instance].world_from_object));
  dwarf->update(0.0, DemoInput{}, d);
  CHECK(dwarf_bounds.extent().y == Approx(3.0f).epsilon(0.05));  // the robot's height
  CHECK(dwarf_bounds.min.y == Approx(0.0f).margin(0.05));
}

// Not run by default (`zrak_cl_tests "[.demo-frames]"`): one 512² frame of each demo at its
// own settings with its point light and with that light as a rectangle (the app's area-light
// key), times printed, written to $ZRAK_DEMO_OUT/<demo>.png, <demo>-area.png when that is set.
// Each frame must be a real picture (check_picture), the area light's a different one, and
// its stats consistent: a positive frame time no smaller than the device time of its stages,
// one camera ray per pixel and sample, one shadow ray per light sample at most per shaded
// ray, the same path rays under either light (lights cast no path rays) and, under the area
// light, over half as many shadow rays per shading point as it has samples.
TEST_CASE("timing: a full-size frame of each of the three scenes", "[cl][.demo-frames]") {
  const char* out = std::getenv("ZRAK_DEMO_OUT");
  for (const std::string& n : demo_names()) {
    CAPTURE(n);
    std::unique_ptr<Demo> demo = make_demo(n);
    AnimatedScene a = demo->build();
    demo->update(1.0, DemoInput{}, a);
    Renderer renderer(test_cl_context(), a.scene);
    renderer.set_instances(a.scene.instances);
    renderer.set_camera(a.scene.camera);
    renderer.set_lights(a.scene.lights);
    const RenderSettings& s = a.scene.settings;
    const size_t pixels = static_cast<size_t>(s.width) * s.height;
    REQUIRE(!a.scene.lights.empty());
    RenderStats point_stats;
    std::vector<float> point_rgb;
    for (bool area : {false, true}) {
      CAPTURE(area);
      int samples_per_light = 1;
      if (area) {
        for (Light& l : a.scene.lights) l.type = LightType::kRectangle;
        renderer.set_lights(a.scene.lights);
        samples_per_light = 0;
        for (const Light& l : a.scene.lights)
          samples_per_light = std::max(samples_per_light, l.samples > 0 ? l.samples : s.area_light_samples);
      }
      RenderStats stats;
      renderer.render(s, &stats);  // warm-up (queues, kernels)
      const std::vector<float> rgb = renderer.render(s, &stats);
      std::printf("demo %s%s: %dx%d depth %d: %.1f ms (%zu camera, %zu secondary, %zu shadow rays)\n", n.c_str(),
                  area ? " (area light)" : "", s.width, s.height, s.max_depth, stats.total_ms, stats.camera_rays,
                  stats.secondary_rays, stats.shadow_rays);
      if (out)
        write_image(std::string(out) + "/" + n + (area ? "-area" : "") + ".png", s.width, s.height, rgb);

      REQUIRE(rgb.size() == pixels * 3);
      check_picture(rgb, s.background);
      CHECK(std::isfinite(stats.total_ms));
      CHECK(stats.total_ms > 0.0);
      double device_ms = 0.0;
      for (double ms : stats.stage_ms) {
        CHECK(ms >= 0.0);
        device_ms += ms;
      }
      CHECK(device_ms > 0.0);
      CHECK(device_ms <= stats.total_ms * 1.01);
      CHECK(stats.camera_rays == pixels * static_cast<size_t>(s.samples_per_pixel));
      CHECK(stats.max_depth_reached <= s.max_depth);
      CHECK(stats.shadow_rays > 0);
      CHECK(stats.shadow_rays <= (stats.camera_rays + stats.secondary_rays) * a.scene.lights.size() *
                                     static_cast<size_t>(samples_per_light));
      if (!area) {
        point_stats = stats;
        point_rgb = rgb;
      } else {
        CHECK(stats.camera_rays == point_stats.camera_rays);
        CHECK(stats.secondary_rays == point_stats.secondary_rays);
        // A small rectangle where the point light was is seen from about the same shading
        // points, each now casting samples_per_light rays where it cast one (≈ 16× here).
        CHECK(samples_per_light > 1);
        CHECK(stats.shadow_rays > point_stats.shadow_rays * static_cast<size_t>(samples_per_light) / 2);
        CHECK(mean_difference(rgb, point_rgb) > 1e-3);  // soft shadows: another picture
      }
    }
  }
}
