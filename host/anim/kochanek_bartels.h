// Kochanek–Bartels (TCB) splines exactly as BART's reference animation code evaluates them
// (docs/bart-format.md, "Animation"): a vec3 spline for translation and scale, and a
// quaternion spline (squad) for rotations given as axis + angle.
//
//   KbSpline path({{0, p0, 0, 0, 0}, {1, p1, 0, 0, 0}, {2, p2, 0, 0, 0}, {3, p3, 0, 0, 0}});
//   DVec3 p = path.evaluate(1.5);          // between p1 and p2
//
// BART's conventions, kept on purpose because the scenes are written for them:
// - n ≥ 4 keys give n − 3 segments, key 1 → 2, …, key n−3 → n−2. The first and the last key
//   only shape tangents: the curve passes through keys 1 … n−2 and never reaches the outer two.
// - Outside [t₁, t_{n−2}] the value is clamped (key 1 before, key n−2 after); no extrapolation.
// - The segment for time t is the first one, scanning from the start, whose end time is > t
//   (some BART curves are not sorted by time; a binary search would pick other segments).
// - Tangents are scaled by the time-adjustment factors 2·Δtᵢ / (tᵢ₊₁ − tᵢ₋₁), so unevenly
//   spaced keys move at a continuous speed. With T = C = B = 0 and even spacing this is
//   Catmull–Rom.
// Tension, continuity and bias follow Kochanek & Bartels (1984): T = 1 gives zero tangents,
// C ≠ 0 a corner, B > 0 overshoots towards the next key.
#pragma once

#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "host/core/math.h"

namespace zrak {

// One key of a vec3 curve.
struct KbKey {
  double time = 0.0;
  DVec3 value{0.0};
  double tension = 0.0, continuity = 0.0, bias = 0.0;
};

// A translation or scale curve.
class KbSpline {
 public:
  // Needs at least 4 keys (ZK_ASSERT; loaders check first and report the file's line).
  explicit KbSpline(std::vector<KbKey> keys);

  DVec3 evaluate(double time) const;
  const std::vector<KbKey>& keys() const { return keys_; }

 private:
  struct Segment {
    DVec3 p0, p1;                   // the values at u = 0 and u = 1
    DVec3 out_tangent, in_tangent;  // per unit of u, at p0 and p1
  };
  std::vector<KbKey> keys_;
  std::vector<double> times_;
  std::vector<Segment> segments_;
};

// One key of a rotation curve: `angle_radians` about `axis`, the axis as the file gives it.
struct KbRotationKey {
  double time = 0.0;
  DVec3 axis{1.0, 0.0, 0.0};
  double angle_radians = 0.0;
  double tension = 0.0, continuity = 0.0, bias = 0.0;
};

// A rotation curve. Choice (BART's reference; docs/bart-format.md): keys become quaternions
// (cos θ/2, sin θ/2 · axis) with the axis NOT normalised, consecutive keys are brought into one
// hemisphere (a flipped key is written back, normalised, before the next segment is set up),
// the TCB tangents are taken in the quaternion logarithm space, and each segment is evaluated
// with squad. The result is turned back into axis + angle and rebuilt as a unit quaternion, so
// the matrix is always a rotation; the acos argument is clamped to [−1, 1] (where the
// reference gives NaN for 4 Robots frames, this gives the identity). Interpolating the
// axis–angle 4-vector with the vec3 spline would be simpler but is not what BART does.
class KbRotationSpline {
 public:
  explicit KbRotationSpline(std::vector<KbRotationKey> keys);  // ≥ 4 keys (ZK_ASSERT)

  glm::dquat evaluate_quaternion(double time) const;  // unit
  glm::dmat3 evaluate(double time) const;             // the rotation matrix of that quaternion
  const std::vector<KbRotationKey>& keys() const { return keys_; }  // after the hemisphere fix

 private:
  struct Segment {
    glm::dquat q1, a, b, q2;  // squad's end points and inner control quaternions
  };
  std::vector<KbRotationKey> keys_;
  std::vector<double> times_;
  std::vector<Segment> segments_;
};

// Which segment and parameter u ∈ [0, 1] BART's lookup picks for `time` among `times`
// (size n ≥ 4): segment j runs from key j+1 to key j+2. Shared by both curves; public for tests.
struct KbSegmentPosition {
  size_t segment = 0;
  double u = 0.0;
};
KbSegmentPosition kb_find_segment(const std::vector<double>& times, double time);

}  // namespace zrak
