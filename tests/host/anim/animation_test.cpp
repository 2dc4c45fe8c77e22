// Clip sampling, skeleton world transforms and playback (host/anim/animation.h), each checked
// against values worked out by hand.
#include <catch2/catch.hpp>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "host/anim/animation.h"

namespace zrak {
namespace {

constexpr float kPi = 3.14159265358979f;

void require_near(const glm::vec3& a, const glm::vec3& b, float eps = 1e-5f) {
  INFO("(" << a.x << ", " << a.y << ", " << a.z << ") vs (" << b.x << ", " << b.y << ", " << b.z << ")");
  REQUIRE(glm::length(a - b) <= eps);
}

glm::vec3 origin(const glm::mat4& m) { return glm::vec3(m[3]); }

// root: T(1,0,0); arm: T(0,2,0) R(90° about z); hand: T(0,0,3) S(2).
Skeleton chain() {
  Skeleton s;
  s.nodes.push_back({"root", -1, {}});
  s.nodes[0].rest.translation = {1, 0, 0};
  s.nodes.push_back({"arm", 0, {}});
  s.nodes[1].rest.translation = {0, 2, 0};
  s.nodes[1].rest.rotation = glm::angleAxis(kPi / 2, glm::vec3(0, 0, 1));
  s.nodes.push_back({"hand", 1, {}});
  s.nodes[2].rest.translation = {0, 0, 3};
  s.nodes[2].rest.scale = glm::vec3(2.0f);
  return s;
}

}  // namespace

TEST_CASE("world transforms of a 3-bone chain are parent x local, by hand", "[anim]") {
  const Skeleton s = chain();
  const std::vector<glm::mat4> w = s.world(s.rest_pose());
  require_near(origin(w[0]), {1, 0, 0});
  require_near(origin(w[1]), {1, 2, 0});
  // hand: the arm's rotation turns its z offset not at all (z axis), so (1, 2, 3)
  require_near(origin(w[2]), {1, 2, 3});
  // hand's x axis: scaled by 2, then turned 90° about z: (0, 2, 0)
  require_near(glm::vec3(w[2][0]), {0, 2, 0});
  require_near(glm::vec3(w[2][1]), {-2, 0, 0});
  // a point (1, 0, 0) in the hand: 2 along the hand's x = (0, 2, 0) from (1, 2, 3)
  require_near(glm::vec3(w[2] * glm::vec4(1, 0, 0, 1)), {1, 4, 3});
}

TEST_CASE("a clip moves only the nodes it has channels for", "[anim]") {
  Character c;
  c.skeleton = chain();
  Clip clip{"bend", 0.0, 2.0, {}};
  NodeChannel root;  // root slides from x = 1 to x = 5 over 2 s
  root.node = 0;
  root.translation = {Interpolation::kLinear, {0.0, 2.0}, {{1, 0, 0}, {5, 0, 0}}};
  clip.channels.push_back(root);
  c.clips.push_back(clip);
  const std::vector<glm::mat4> w = c.pose(0.5);  // root at x = 2
  require_near(origin(w[0]), {2, 0, 0});
  require_near(origin(w[1]), {2, 2, 0});      // arm keeps its rest offset and rotation
  require_near(origin(w[2]), {2, 2, 3});
  require_near(glm::vec3(w[2][0]), {0, 2, 0});
}

TEST_CASE("tracks interpolate step, linear and slerp as written", "[anim]") {
  Track<glm::vec3> t{Interpolation::kStep, {1.0, 2.0, 4.0}, {{0, 0, 0}, {10, 0, 0}, {20, 0, 0}}};
  require_near(sample(t, 0.0), {0, 0, 0});    // before the first key: the first value
  require_near(sample(t, 1.99), {0, 0, 0});
  require_near(sample(t, 2.0), {10, 0, 0});
  require_near(sample(t, 9.0), {20, 0, 0});   // after the last: the last value
  t.mode = Interpolation::kLinear;
  require_near(sample(t, 3.0), {15, 0, 0});

  // slerp from 0° to 90° about y at a quarter: 22.5°
  Track<glm::quat> r{Interpolation::kLinear, {0.0, 1.0},
                     {glm::quat(1, 0, 0, 0), glm::angleAxis(kPi / 2, glm::vec3(0, 1, 0))}};
  const glm::quat q = sample(r, 0.25);
  const float half = kPi / 16;
  REQUIRE(q.w == Approx(std::cos(half)).margin(1e-6));
  REQUIRE(q.y == Approx(std::sin(half)).margin(1e-6));
  // the shorter arc: the same rotation written as -q gives the same result
  r.values[1] = -r.values[1];
  const glm::quat q2 = sample(r, 0.25);
  REQUIRE(std::abs(glm::dot(q, q2)) == Approx(1.0f).margin(1e-6));
}

TEST_CASE("cubic spline tracks follow the glTF Hermite formula", "[anim]") {
  // keys at 1 s and 3 s (td = 2): values 0 and 1, out-tangent of key 0 = 0.5, in-tangent of
  // key 1 = -1. At s = 0.25: (2s³-3s²+1)·0 + td(s³-2s²+s)·0.5 + (-2s³+3s²)·1 + td(s³-s²)·(-1)
  Track<glm::vec3> t{Interpolation::kCubicSpline, {1.0, 3.0},
                     {{9, 9, 9}, {0, 0, 0}, {0.5f, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {9, 9, 9}}};
  const double s = 0.25;
  const double expected = 2 * (s * s * s - 2 * s * s + s) * 0.5 + (-2 * s * s * s + 3 * s * s) +
                          2 * (s * s * s - s * s) * -1.0;
  REQUIRE(sample(t, 1.5).x == Approx(expected).margin(1e-6));
  require_near(sample(t, 0.0), {0, 0, 0});  // held values are the key values, not tangents
  require_near(sample(t, 5.0), {1, 0, 0});
}

TEST_CASE("cycle-all plays every clip once, in order, then again", "[anim]") {
  Character c;
  c.skeleton.nodes.push_back({"n", -1, {}});
  const double durations[] = {1.0, 2.0, 0.5};
  for (int i = 0; i < 3; ++i) {
    NodeChannel ch;  // clip i holds the node at x = 10 + i
    ch.translation = {Interpolation::kStep, {0.0}, {{10.0f + i, 0, 0}}};
    c.clips.push_back({"clip" + std::to_string(i), 0.0, durations[i], {ch}});
  }
  c.cycle_all();
  const struct { double at; int clip; double time; } expect[] = {
      {0.0, 0, 0.0}, {0.5, 0, 0.5}, {1.0, 1, 0.0}, {2.9, 1, 1.9}, {3.1, 2, 0.1},
      {3.5, 0, 0.0}, {4.75, 1, 0.25}, {-0.25, 2, 0.25}, {35.0 + 3.25, 2, 0.25}};
  for (const auto& e : expect) {
    INFO("at " << e.at << " s");
    const Character::ClipTime ct = c.clip_at(e.at);
    REQUIRE(ct.clip == e.clip);
    REQUIRE(ct.time == Approx(e.time).margin(1e-9));
    REQUIRE(origin(c.pose(e.at)[0]).x == Approx(10.0 + e.clip));
  }

  c.play("clip1");  // a single clip loops on its own
  REQUIRE(c.clip_at(5.5).clip == 1);
  REQUIRE(c.clip_at(5.5).time == Approx(1.5));
  REQUIRE_THROWS_WITH(c.play("nope"), Catch::Contains("clip0, clip1, clip2"));
  REQUIRE_THROWS(c.play(3));
}

}  // namespace zrak
