// Keyframe sampling, skeleton poses and clip playback (animation.h). CUBICSPLINE follows the
// glTF 2.0 specification, Appendix C: for keys k, k+1 with times t_k, t_k+1, td = t_k+1 - t_k
// and s = (t - t_k) / td,
//   p(s) = (2s³ - 3s² + 1) v_k + td (s³ - 2s² + s) b_k + (-2s³ + 3s²) v_k+1 + td (s³ - s²) a_k+1
// where b_k is key k's out-tangent and a_k+1 key k+1's in-tangent; rotations are normalised
// afterwards. LINEAR rotations use slerp along the shorter arc.
#include "host/anim/animation.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "host/core/check.h"

namespace zrak {
namespace {

// Where t falls among a track's key times: between key k and k + 1 at fraction s, or held
// at key k (before the first key, after the last, or a single key).
struct Segment {
  size_t k = 0;
  double s = 0.0;
  double td = 0.0;  // t_k+1 - t_k; 0 when held
  bool held = true;
};

Segment find_segment(const std::vector<double>& times, double t) {
  // !(t > front) rather than t <= front: NaN (refused by the callers) stays at the first key.
  if (times.size() == 1 || !(t > times.front())) return {};
  if (t >= times.back()) return {times.size() - 1, 0.0, 0.0, true};
  // upper_bound is end() only when the keys are out of order or the last is NaN (Assimp's
  // tracks are not checked; fuzz_ms3d): k stays on the last segment instead of reading past it.
  const size_t k = std::min(static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()),
                            times.size() - 1) - 1;
  const double td = times[k + 1] - times[k];
  return {k, (t - times[k]) / td, td, false};
}

// The value of key k (the middle one of three for a cubic spline).
template <typename T>
const T& key_value(const Track<T>& track, size_t k) {
  return track.mode == Interpolation::kCubicSpline ? track.values[3 * k + 1] : track.values[k];
}

// glTF's Hermite segment between keys k and k + 1; V is a vector type (vec3, vec4).
template <typename V>
V hermite(const V& v0, const V& b0, const V& v1, const V& a1, const Segment& g) {
  const double s = g.s, s2 = s * s, s3 = s2 * s;
  const auto h = [](double x) { return static_cast<float>(x); };
  return h(2 * s3 - 3 * s2 + 1) * v0 + h(g.td * (s3 - 2 * s2 + s)) * b0 +
         h(-2 * s3 + 3 * s2) * v1 + h(g.td * (s3 - s2)) * a1;
}

glm::vec4 as_vec4(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }

}  // namespace

Vec3 sample(const Track<Vec3>& track, double t) {
  require_finite_time(t, "animation track");
  const Segment g = find_segment(track.times, t);
  if (g.held || track.mode == Interpolation::kStep) return key_value(track, g.k);
  if (track.mode == Interpolation::kLinear)
    return glm::mix(track.values[g.k], track.values[g.k + 1], static_cast<float>(g.s));
  const std::vector<Vec3>& v = track.values;
  return hermite(v[3 * g.k + 1], v[3 * g.k + 2], v[3 * g.k + 4], v[3 * g.k + 3], g);
}

glm::quat sample(const Track<glm::quat>& track, double t) {
  require_finite_time(t, "animation track");
  const Segment g = find_segment(track.times, t);
  if (g.held || track.mode == Interpolation::kStep) return glm::normalize(key_value(track, g.k));
  if (track.mode == Interpolation::kLinear)
    return glm::normalize(
        glm::slerp(track.values[g.k], track.values[g.k + 1], static_cast<float>(g.s)));
  const std::vector<glm::quat>& q = track.values;
  const glm::vec4 p = hermite(as_vec4(q[3 * g.k + 1]), as_vec4(q[3 * g.k + 2]),
                              as_vec4(q[3 * g.k + 4]), as_vec4(q[3 * g.k + 3]), g);
  return glm::normalize(glm::quat(p.w, p.x, p.y, p.z));
}

glm::mat4 LocalTransform::matrix() const {
  const glm::mat4 t = glm::translate(glm::mat4(1.0f), translation);
  return t * glm::mat4_cast(rotation) * glm::scale(glm::mat4(1.0f), scale);
}

void Clip::apply(double t, std::vector<LocalTransform>& local) const {
  const double at = start + t;
  for (const NodeChannel& c : channels) {
    LocalTransform& l = local[static_cast<size_t>(c.node)];
    if (!c.translation.empty()) l.translation = sample(c.translation, at);
    if (!c.rotation.empty()) l.rotation = sample(c.rotation, at);
    if (!c.scale.empty()) l.scale = sample(c.scale, at);
  }
}

int Skeleton::find(const std::string& name) const {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<LocalTransform> Skeleton::rest_pose() const {
  std::vector<LocalTransform> local;
  local.reserve(nodes.size());
  for (const SkeletonNode& n : nodes) local.push_back(n.rest);
  return local;
}

std::vector<glm::mat4> Skeleton::world(const std::vector<LocalTransform>& local) const {
  ZK_ASSERT(local.size() == nodes.size(), "one local transform per node");
  std::vector<glm::mat4> world(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) {
    const int p = nodes[i].parent;
    ZK_ASSERT(p < static_cast<int>(i), "parents before children");
    world[i] = p < 0 ? local[i].matrix() : world[static_cast<size_t>(p)] * local[i].matrix();
  }
  return world;
}

void Character::play(size_t clip) {
  if (clip >= clips.size())
    throw Error("character has " + std::to_string(clips.size()) + " clips; there is no clip " +
                std::to_string(clip));
  playing_ = clip;
  cycle_ = false;
}

void Character::play(const std::string& name) {
  std::string names;
  for (size_t i = 0; i < clips.size(); ++i) {
    if (clips[i].name == name) return play(i);
    names += (i ? ", " : "") + clips[i].name;
  }
  throw Error("character has no clip '" + name + "' (its clips: " + names + ")");
}

void Character::cycle_all() { cycle_ = true; }

namespace {
// x wrapped into [0, period); period > 0.
double wrap(double x, double period) {
  const double w = std::fmod(x, period);
  return w < 0.0 ? w + period : w;
}
}  // namespace

Character::ClipTime Character::clip_at(double seconds) const {
  require_finite_time(seconds, "character animation");
  if (clips.empty()) return {};
  if (!cycle_) {
    const Clip& c = clips[playing_];
    return {static_cast<int>(playing_), c.duration > 0.0 ? wrap(seconds, c.duration) : 0.0};
  }
  double total = 0.0;
  for (const Clip& c : clips) total += c.duration;
  if (!(total > 0.0)) return {0, 0.0};
  double t = wrap(seconds, total);
  for (size_t i = 0; i < clips.size(); ++i) {
    if (t < clips[i].duration) return {static_cast<int>(i), t};
    t -= clips[i].duration;
  }
  // Rounding left t at the very end of the sequence: that is the start of the first clip.
  return {0, 0.0};
}

std::vector<LocalTransform> Character::local_pose(double seconds) const {
  std::vector<LocalTransform> local = skeleton.rest_pose();
  const ClipTime ct = clip_at(seconds);
  if (ct.clip >= 0) clips[static_cast<size_t>(ct.clip)].apply(ct.time, local);
  return local;
}

std::vector<glm::mat4> Character::pose(double seconds) const {
  return skeleton.world(local_pose(seconds));
}

}  // namespace zrak
