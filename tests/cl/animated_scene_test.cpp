// Animated scenes through the renderer: BART's two scenes and a character, frame by frame.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "host/render/renderer.h"
#include "host/animated/animated_scene.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/test_meshes.h"

using namespace zrak;

namespace {

std::vector<float> render_at(AnimatedScene& a, Renderer& renderer, const RenderSettings& s, double t) {
  a.apply(t);
  renderer.set_instances(a.scene.instances);
  renderer.set_camera(a.scene.camera);
  renderer.set_lights(a.scene.lights);
  return renderer.render(s);
}

// A real picture: finite, many distinct values, not all one colour.
void check_picture(const std::vector<float>& rgb) {
  std::vector<float> values;
  for (size_t i = 0; i < rgb.size(); i += 3) {
    REQUIRE(std::isfinite(rgb[i] + rgb[i + 1] + rgb[i + 2]));
    values.push_back(rgb[i] + rgb[i + 1] + rgb[i + 2]);
  }
  std::sort(values.begin(), values.end());
  CHECK(std::unique(values.begin(), values.end()) - values.begin() > 300);
  CHECK(values[values.size() / 2] > 0.05f);  // most of the frame is lit, not background
}

// Values that differ in any bit (a printable count where == on the vectors prints them all).
size_t differing_values(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) n += std::memcmp(&a[i], &b[i], sizeof(float)) != 0;
  return n;
}

double mean_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d += std::fabs(a[i] - b[i]);
  return d / a.size();
}

}  // namespace

TEST_CASE("animated scenes: a frame of BART's Robots and Kitchen renders, and later frames move", "[cl]") {
  for (const std::string& path : {test::source_path("scenes/bart/robots/aff/Robot.aff"),
                                  test::source_path("scenes/bart/kitchen/aff/kitchen.aff")}) {
    CAPTURE(path);
    AnimatedScene a = load_animated_scene(path);
    REQUIRE(a.frame_count == 800);
    Renderer renderer(test_cl_context(), a.scene);
    RenderSettings s = a.scene.settings;
    s.width = s.height = 48;
    s.max_depth = 2;
    const std::vector<float> first = render_at(a, renderer, s, a.frame_time(100));
    check_picture(first);
    const std::vector<float> later = render_at(a, renderer, s, a.frame_time(500));
    check_picture(later);
    CHECK(mean_difference(first, later) > 0.02);
  }
}

// The README promises the same image bit for bit. A frame is a function of the scene at t
// alone: not of the frames rendered before it (buffers reused), nor of the order rays reach
// the queues (atomic slots) and so the packets they are traced in, nor of the packet width.
// (Before ties between hits at the same t were broken by id, Kitchen's frame 100 came out
// two ways, about one run in eight: 50 repeats catch a 1-in-10 flake 99.5 % of the time.)
TEST_CASE("animated scenes: the same time gives the same frame bit for bit, 50 times over and at packet widths 1, 8, 16",
          "[cl]") {
  for (const std::string& path : {test::source_path("scenes/bart/robots/aff/Robot.aff"),
                                  test::source_path("scenes/bart/kitchen/aff/kitchen.aff")}) {
    CAPTURE(path);
    AnimatedScene a = load_animated_scene(path);
    RenderSettings s = a.scene.settings;
    s.width = s.height = 48;
    s.max_depth = 2;
    Renderer renderer(test_cl_context(), a.scene);
    const std::vector<float> first = render_at(a, renderer, s, a.frame_time(100));
    int differing_runs = 0;
    for (int run = 0; run < 50; ++run) {
      render_at(a, renderer, s, a.frame_time(500));
      differing_runs += differing_values(render_at(a, renderer, s, a.frame_time(100)), first) != 0;
    }
    CHECK(differing_runs == 0);
    for (int width : {1, 8, 16}) {
      CAPTURE(width);
      Renderer other(test_cl_context(), a.scene, width);
      CHECK(differing_values(render_at(a, other, s, a.frame_time(100)), first) == 0);
    }
  }
}

TEST_CASE("animated scenes: a character's pose differs between clips and between times", "[cl]") {
  AnimatedScene a = load_animated_scene(test::source_path("scenes/characters/robot-expressive/RobotExpressive.glb"));
  REQUIRE(a.characters.size() == 1);
  REQUIRE(a.characters[0].character.clips.size() == 14);
  Renderer renderer(test_cl_context(), a.scene);
  RenderSettings s = a.scene.settings;
  s.width = s.height = 48;
  Character& robot = a.characters[0].character;
  robot.play("Idle");
  const std::vector<float> idle = render_at(a, renderer, s, 0.5);
  robot.play("Wave");
  const std::vector<float> wave = render_at(a, renderer, s, 0.5);
  const std::vector<float> wave_later = render_at(a, renderer, s, 1.2);
  CHECK(mean_difference(idle, wave) > 1e-3);
  CHECK(mean_difference(wave, wave_later) > 1e-3);
  size_t drawn = 0;
  for (size_t i = 0; i < wave.size(); i += 3) drawn += wave[i] + wave[i + 1] + wave[i + 2] > 0.0f;
  CHECK(drawn > wave.size() / 3 / 10);
}
