// Kochanek–Bartels splines as BART evaluates them: keys are hit, T = C = B = 0 is Catmull–Rom,
// a hand-computed TCB case, clamping, BART's segment lookup on unsorted keys, and rotations.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "host/anim/kochanek_bartels.h"

using zrak::DVec3;
using zrak::KbKey;
using zrak::KbRotationKey;
using zrak::KbRotationSpline;
using zrak::KbSpline;

namespace {

void check_vec(const DVec3& got, const DVec3& want, double eps = 1e-12) {
  INFO("got (" << got.x << ", " << got.y << ", " << got.z << "), want (" << want.x << ", "
               << want.y << ", " << want.z << ")");
  CHECK(got.x == Approx(want.x).margin(eps));
  CHECK(got.y == Approx(want.y).margin(eps));
  CHECK(got.z == Approx(want.z).margin(eps));
}

void check_mat(const glm::dmat3& got, const glm::dmat3& want, double eps = 1e-9) {
  for (int c = 0; c < 3; ++c) check_vec(got[c], want[c], eps);
}

// Unevenly spaced keys with every TCB parameter in use.
std::vector<KbKey> uneven_keys() {
  return {{0.0, {0, 0, 0}, 0.0, 0.0, 0.0},   {0.7, {1, 2, -1}, 0.3, -0.2, 0.5},
          {2.0, {3, 1, 0}, -0.4, 0.6, -0.1}, {2.5, {2, 5, 4}, 0.0, 0.0, 0.9},
          {4.0, {-1, 0, 2}, 0.8, 0.1, 0.0},  {4.2, {0, 0, 1}, 0.0, 0.0, 0.0}};
}

// Catmull–Rom through p1 … p2 with neighbours p0, p3, u ∈ [0, 1] (the textbook matrix form).
DVec3 catmull_rom(const DVec3& p0, const DVec3& p1, const DVec3& p2, const DVec3& p3, double u) {
  return 0.5 * (2.0 * p1 + (p2 - p0) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u * u +
                (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * u * u * u);
}

glm::dmat3 rotation_z(double degrees) {
  return glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(degrees), DVec3(0, 0, 1)));
}

}  // namespace

TEST_CASE("a KB spline passes through every inner key and is clamped outside them", "[anim][aff]") {
  const std::vector<KbKey> keys = uneven_keys();
  const KbSpline spline(keys);
  // BART's curves never reach the first and the last key: those only shape tangents.
  for (size_t i = 1; i + 1 < keys.size(); ++i) check_vec(spline.evaluate(keys[i].time), keys[i].value);
  check_vec(spline.evaluate(-10.0), keys[1].value);
  check_vec(spline.evaluate(0.35), keys[1].value);
  check_vec(spline.evaluate(4.1), keys[4].value);
  check_vec(spline.evaluate(99.0), keys[4].value);
}

TEST_CASE("a KB spline with T = C = B = 0 and even spacing is Catmull–Rom", "[anim][aff]") {
  const std::vector<DVec3> p = {{0, 0, 0}, {1, 2, 0}, {3, 3, 1}, {4, 1, 2}, {6, 0, -1}, {7, 2, 0}};
  std::vector<KbKey> keys;
  for (size_t i = 0; i < p.size(); ++i) keys.push_back({0.5 * double(i), p[i], 0.0, 0.0, 0.0});
  const KbSpline spline(keys);
  for (size_t seg = 0; seg + 3 < p.size(); ++seg)
    for (double u : {0.0, 0.1, 0.25, 0.5, 0.8, 0.99}) {
      INFO("segment " << seg << ", u = " << u);
      check_vec(spline.evaluate(0.5 * (double(seg) + 1.0 + u)),
                catmull_rom(p[seg], p[seg + 1], p[seg + 2], p[seg + 3], u), 1e-12);
    }
}

TEST_CASE("a KB spline with tension, bias and uneven spacing gives the hand-computed values", "[anim][aff]") {
  // Keys (t, x): (0, 0), (1, 1) with T = 0.5, (3, 3) with B = 0.5, (4, 2). The one segment, 1 → 2:
  //   outgoing at key 1: a = 2·2/(3−0) = 4/3, ½(1−T) = 0.25 for both differences:
  //     D⁺ = 4/3 · (0.25·1 + 0.25·2) = 1
  //   incoming at key 2: b = 2·2/(4−1) = 4/3, ½(1+B) = 0.75 on Δ = 2, ½(1−B) = 0.25 on −1:
  //     D⁻ = 4/3 · (0.75·2 − 0.25) = 5/3
  //   u = 0.5 (t = 2):  0.5·1 + 0.125·1 + 0.5·3 − 0.125·5/3 = 23/12
  //   u = 0.25 (t = 1.5): 0.84375·1 + 0.140625·1 + 0.15625·3 − 0.046875·5/3 = 11/8
  const KbSpline spline({{0, {0, 0, 0}, 0, 0, 0}, {1, {1, 0, 0}, 0.5, 0, 0},
                         {3, {3, 0, 0}, 0, 0, 0.5}, {4, {2, 0, 0}, 0, 0, 0}});
  check_vec(spline.evaluate(2.0), DVec3(23.0 / 12.0, 0, 0));
  check_vec(spline.evaluate(1.5), DVec3(11.0 / 8.0, 0, 0));
}

TEST_CASE("a KB spline with tension, continuity and bias all non-zero gives the hand-computed values", "[anim][aff]") {
  // Keys (t, x): (0, 0), (1, 1) with T = 0.2, C = 0.5, B = 0.25, (3, 3) with T = 0.5, C = −0.5,
  // B = 0.5, (6, 2). Kochanek & Bartels (1984), docs/bart-format.md "Animation"; the one segment, 1 → 2:
  //   outgoing at key 1: a = 2·(3−1)/(3−0) = 4/3,
  //     ½(1−T)(1+C)(1+B) = 0.4·1.5·1.25 = 0.75 on P1 − P0 = 1,
  //     ½(1−T)(1−C)(1−B) = 0.4·0.5·0.75 = 0.15 on Δ = 2:   D⁺ = 4/3 · (0.75 + 0.3) = 1.4
  //   incoming at key 2: b = 2·(3−1)/(6−1) = 4/5,
  //     ½(1−T)(1−C)(1+B) = 0.25·1.5·1.5 = 0.5625 on Δ = 2,
  //     ½(1−T)(1+C)(1−B) = 0.25·0.5·0.5 = 0.0625 on P3 − P2 = −1:   D⁻ = 0.8 · 1.0625 = 0.85
  //   (with C's sign flipped: D⁺ = 4/3·(0.25 + 0.9) = 1.5333, D⁻ = 0.8·(0.375 − 0.1875) = 0.15)
  //   u = 0.5 (t = 2):    0.5·1 + 0.125·1.4 + 0.5·3 − 0.125·0.85 = 2.06875
  //   u = 0.25 (t = 1.5): 0.84375·1 + 0.140625·1.4 + 0.15625·3 − 0.046875·0.85 = 1.46953125
  //   slopes (per second: the tangent over the segment's 2 s): 0.7 leaving key 1, 0.425 at key 2.
  const KbSpline spline({{0, {0, 0, 0}, 0, 0, 0}, {1, {1, 0, 0}, 0.2, 0.5, 0.25},
                         {3, {3, 0, 0}, 0.5, -0.5, 0.5}, {6, {2, 0, 0}, 0, 0, 0}});
  check_vec(spline.evaluate(2.0), DVec3(2.06875, 0, 0));
  check_vec(spline.evaluate(1.5), DVec3(1.46953125, 0, 0));
  const double h = 1e-6;
  CHECK((spline.evaluate(1.0 + h).x - spline.evaluate(1.0).x) / h == Approx(0.7).margin(1e-5));
  CHECK((spline.evaluate(3.0).x - spline.evaluate(3.0 - h).x) / h == Approx(0.425).margin(1e-5));
}

TEST_CASE("a KB key with continuity C ≠ 0 is a corner: its incoming and outgoing slopes differ", "[anim][aff]") {
  // Keys at t = 0 … 4 (even: every time adjustment is 1), x = 0, 1, 3, 4, 6; key 2 (x = 3) has
  // C = 0.5, T = B = 0. Its neighbours' differences: P2 − P1 = 2 behind, P3 − P2 = 1 ahead.
  //   arriving (segment 1 → 2, at u = 1): D⁻ = ½(1−C)·2 + ½(1+C)·1 = 0.5 + 0.75 = 1.25
  //   leaving  (segment 2 → 3, at u = 0): D⁺ = ½(1+C)·2 + ½(1−C)·1 = 1.5 + 0.25 = 1.75
  // With C = 0 both would be the Catmull–Rom 1.5; with C = −0.5 they swap (1.75 in, 1.25 out).
  // Mid-segment 2 → 3 (u = 0.5): key 3's incoming tangent is Catmull–Rom, ½(1 + 2) = 1.5:
  //   0.5·3 + 0.125·1.75 + 0.5·4 − 0.125·1.5 = 3.53125
  const KbSpline spline({{0, {0, 0, 0}, 0, 0, 0}, {1, {1, 0, 0}, 0, 0, 0}, {2, {3, 0, 0}, 0, 0.5, 0},
                         {3, {4, 0, 0}, 0, 0, 0}, {4, {6, 0, 0}, 0, 0, 0}});
  const double h = 1e-6;
  const double in = (spline.evaluate(2.0).x - spline.evaluate(2.0 - h).x) / h;
  const double out = (spline.evaluate(2.0 + h).x - spline.evaluate(2.0).x) / h;
  CHECK(in == Approx(1.25).margin(1e-5));
  CHECK(out == Approx(1.75).margin(1e-5));
  check_vec(spline.evaluate(2.0), DVec3(3, 0, 0));  // still through the key: C bends, it does not jump
  check_vec(spline.evaluate(2.5), DVec3(3.53125, 0, 0));
}

TEST_CASE("BART's segment lookup takes the first segment ending after t, even on unsorted keys", "[anim][aff]") {
  // Like Robot1's gun_rot1: times run to 48, jump back to 42 and go on to 50.
  const std::vector<double> times = {0, 0, 48, 42, 50, 50};
  zrak::KbSegmentPosition at = zrak::kb_find_segment(times, 45.0);
  CHECK(at.segment == 0);
  CHECK(at.u == Approx(45.0 / 48.0));
  at = zrak::kb_find_segment(times, 49.0);
  CHECK(at.segment == 2);
  CHECK(at.u == Approx(7.0 / 8.0));
  at = zrak::kb_find_segment(times, -1.0);
  CHECK((at.segment == 0 && at.u == 0.0));
  at = zrak::kb_find_segment(times, 50.0);
  CHECK((at.segment == 2 && at.u == 1.0));
}

TEST_CASE("a KB rotation spline hits its keys, also across a hemisphere flip", "[anim][aff]") {
  // 200° steps about z: the quaternions of consecutive keys lie in opposite hemispheres.
  std::vector<KbRotationKey> keys;
  for (int i = 0; i < 6; ++i)
    keys.push_back({double(i), DVec3(0, 0, 1), glm::radians(200.0 * i), 0.2 * i - 0.5, 0.1, -0.3});
  const KbRotationSpline spline(keys);
  for (int i = 1; i < 5; ++i) {
    INFO("key " << i);
    check_mat(spline.evaluate(double(i)), rotation_z(200.0 * i));
  }
  check_mat(spline.evaluate(-3.0), rotation_z(200.0));
  check_mat(spline.evaluate(7.0), rotation_z(800.0));
}

TEST_CASE("KB rotation keys evenly spaced about one axis turn at a constant rate", "[anim][aff]") {
  // Equal steps give equal logarithms, so the TCB tangents equal the chord and squad is slerp.
  const KbRotationSpline spline({{0, DVec3(0, 0, 1), glm::radians(0.0), 0, 0, 0},
                                 {1, DVec3(0, 0, 1), glm::radians(30.0), 0, 0, 0},
                                 {2, DVec3(0, 0, 1), glm::radians(60.0), 0, 0, 0},
                                 {3, DVec3(0, 0, 1), glm::radians(90.0), 0, 0, 0}});
  for (double u : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    INFO("u = " << u);
    check_mat(spline.evaluate(1.0 + u), rotation_z(30.0 + 30.0 * u));
  }
  const glm::dquat q = spline.evaluate_quaternion(1.5);
  CHECK(glm::length(q) == Approx(1.0));
}
