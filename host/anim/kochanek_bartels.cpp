#include "host/anim/kochanek_bartels.h"

#include <algorithm>
#include <cmath>

#include "host/core/check.h"

namespace zrak {
namespace {

// The reference's threshold below which log, exp and slerp fall back to their linear forms.
constexpr double kQuatEpsilon = 1e-3;

// 2·Δtᵢ / span: rescales a tangent from the neighbouring keys' spacing to this segment's.
// A zero span (non-monotonic keys; BART would divide by zero) leaves the tangent unscaled.
double time_adjust(double segment_duration, double span) {
  return span != 0.0 ? 2.0 * segment_duration / span : 1.0;
}

// The TCB weights of a key: its outgoing tangent is out_back·(Pᵢ − Pᵢ₋₁) + out_ahead·(Pᵢ₊₁ − Pᵢ),
// its incoming one in_back·(Pᵢ − Pᵢ₋₁) + in_ahead·(Pᵢ₊₁ − Pᵢ).
struct TcbWeights {
  double out_back, out_ahead, in_back, in_ahead;
};

TcbWeights tcb_weights(double t, double c, double b) {
  const double h = 0.5 * (1.0 - t);
  return {h * (1.0 + c) * (1.0 + b), h * (1.0 - c) * (1.0 - b),
          h * (1.0 - c) * (1.0 + b), h * (1.0 + c) * (1.0 - b)};
}

template <typename Key>
std::vector<double> key_times(const std::vector<Key>& keys) {
  std::vector<double> times;
  for (const Key& k : keys) times.push_back(k.time);
  return times;
}

DVec3 hermite(const DVec3& p0, const DVec3& m0, const DVec3& p1, const DVec3& m1, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2.0 * u3 - 3.0 * u2 + 1.0) * p0 + (u3 - 2.0 * u2 + u) * m0 + (-2.0 * u3 + 3.0 * u2) * p1 +
         (u3 - u2) * m1;
}

// --- Quaternion helpers, as BART's reference defines them (docs/bart-format.md) -------------

DVec3 vec(const glm::dquat& q) { return DVec3(q.x, q.y, q.z); }

// The key's quaternion (cos θ/2, sin θ/2 · axis), the axis as given (not normalised).
glm::dquat key_quaternion(const KbRotationKey& k) {
  const DVec3 v = std::sin(0.5 * k.angle_radians) * k.axis;
  return glm::dquat(std::cos(0.5 * k.angle_radians), v.x, v.y, v.z);
}

DVec3 quat_log(const glm::dquat& q) {
  if (std::abs(q.w) < 1.0) {
    const double angle = std::acos(q.w), s = std::sin(angle);
    if (s >= kQuatEpsilon) return (angle / s) * vec(q);
  }
  return vec(q);
}

glm::dquat quat_exp(const DVec3& v) {
  const double angle = glm::length(v), s = std::sin(angle);
  const DVec3 xyz = std::abs(s) >= kQuatEpsilon ? (s / angle) * v : v;
  return glm::dquat(std::cos(angle), xyz.x, xyz.y, xyz.z);
}

// No hemisphere check: the keys were brought into one hemisphere at setup.
glm::dquat quat_slerp(const glm::dquat& p, const glm::dquat& q, double u) {
  const double angle = std::acos(std::clamp(glm::dot(p, q), -1.0, 1.0)), s = std::sin(angle);
  if (s < kQuatEpsilon) return p;
  return (std::sin((1.0 - u) * angle) / s) * p + (std::sin(u * angle) / s) * q;
}

glm::dquat squad(const glm::dquat& p, const glm::dquat& a, const glm::dquat& b,
                 const glm::dquat& q, double u) {
  return quat_slerp(quat_slerp(p, q, u), quat_slerp(a, b, u), 2.0 * u * (1.0 - u));
}

// Axis + angle of q (the angle from w alone, clamped), the axis normalised; (1, 0, 0) and 0
// when q has no vector part.
void to_axis_angle(const glm::dquat& q, DVec3& axis, double& angle) {
  const double len = glm::length(vec(q));
  angle = len > 0.0 ? 2.0 * std::acos(std::clamp(q.w, -1.0, 1.0)) : 0.0;
  axis = len > 0.0 ? vec(q) / len : DVec3(1.0, 0.0, 0.0);
}

}  // namespace

KbSegmentPosition kb_find_segment(const std::vector<double>& times, double time) {
  ZK_ASSERT(times.size() >= 4, "a Kochanek–Bartels curve has at least 4 keys");
  const size_t n = times.size(), last = n - 4;
  if (time <= times[1]) return {0, 0.0};
  if (time >= times[n - 2]) return {last, 1.0};
  // Here times[j+1] <= time < times[j+2], so the segment has a non-zero length.
  for (size_t j = 0; j <= last; ++j)
    if (time < times[j + 2]) return {j, (time - times[j + 1]) / (times[j + 2] - times[j + 1])};
  return {last, 1.0};  // unsorted keys whose inner times all lie at or below `time`
}

// --- KbSpline ------------------------------------------------------------------------------

KbSpline::KbSpline(std::vector<KbKey> keys) : keys_(std::move(keys)), times_(key_times(keys_)) {
  ZK_ASSERT(keys_.size() >= 4, "a Kochanek–Bartels curve has at least 4 keys");
  for (size_t i = 1; i + 2 < keys_.size(); ++i) {
    const KbKey &k0 = keys_[i - 1], &k1 = keys_[i], &k2 = keys_[i + 1], &k3 = keys_[i + 2];
    const DVec3 delta = k2.value - k1.value;
    const double duration = k2.time - k1.time;
    const TcbWeights w1 = tcb_weights(k1.tension, k1.continuity, k1.bias);
    const TcbWeights w2 = tcb_weights(k2.tension, k2.continuity, k2.bias);
    Segment s;
    s.p0 = k1.value;
    s.p1 = k2.value;
    s.out_tangent = time_adjust(duration, k2.time - k0.time) *
                    (w1.out_back * (k1.value - k0.value) + w1.out_ahead * delta);
    s.in_tangent = time_adjust(duration, k3.time - k1.time) *
                   (w2.in_back * delta + w2.in_ahead * (k3.value - k2.value));
    segments_.push_back(s);
  }
}

DVec3 KbSpline::evaluate(double time) const {
  const KbSegmentPosition at = kb_find_segment(times_, time);
  const Segment& s = segments_[at.segment];
  return hermite(s.p0, s.out_tangent, s.p1, s.in_tangent, at.u);
}

// --- KbRotationSpline ------------------------------------------------------------------------

KbRotationSpline::KbRotationSpline(std::vector<KbRotationKey> keys) : keys_(std::move(keys)) {
  ZK_ASSERT(keys_.size() >= 4, "a Kochanek–Bartels curve has at least 4 keys");
  times_ = key_times(keys_);
  // Segments in increasing order: the hemisphere fix of one rewrites a key the next one reads.
  for (size_t i = 1; i + 2 < keys_.size(); ++i) {
    const KbRotationKey &k0 = keys_[i - 1], &k1 = keys_[i], &k3 = keys_[i + 2];
    KbRotationKey& k2 = keys_[i + 1];
    const glm::dquat q0 = key_quaternion(k0), q1 = key_quaternion(k1), q3 = key_quaternion(k3);
    glm::dquat q2 = key_quaternion(k2);
    if (glm::dot(q1, q2) < 0.0) {
      q2 = -q2;
      to_axis_angle(q2, k2.axis, k2.angle_radians);
    }

    const DVec3 l = quat_log(glm::conjugate(q1) * q2);
    const double duration = k2.time - k1.time;
    const TcbWeights w1 = tcb_weights(k1.tension, k1.continuity, k1.bias);
    const TcbWeights w2 = tcb_weights(k2.tension, k2.continuity, k2.bias);
    const DVec3 t_out = time_adjust(duration, k2.time - k0.time) *
                        (w1.out_ahead * l + w1.out_back * quat_log(glm::conjugate(q0) * q1));
    const DVec3 t_in = time_adjust(duration, k3.time - k1.time) *
                       (w2.in_back * l + w2.in_ahead * quat_log(glm::conjugate(q2) * q3));
    segments_.push_back({q1, q1 * quat_exp(0.5 * (t_out - l)), q2 * quat_exp(0.5 * (l - t_in)), q2});
  }
}

glm::dquat KbRotationSpline::evaluate_quaternion(double time) const {
  const KbSegmentPosition at = kb_find_segment(times_, time);
  const Segment& s = segments_[at.segment];
  DVec3 axis;
  double angle = 0.0;
  to_axis_angle(squad(s.q1, s.a, s.b, s.q2, at.u), axis, angle);
  const DVec3 v = std::sin(0.5 * angle) * axis;
  return glm::dquat(std::cos(0.5 * angle), v.x, v.y, v.z);
}

glm::dmat3 KbRotationSpline::evaluate(double time) const {
  return glm::mat3_cast(evaluate_quaternion(time));
}

}  // namespace zrak
