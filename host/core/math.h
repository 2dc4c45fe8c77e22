// GLM aliases and the few geometric helpers the host shares.
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace zrak {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using DVec3 = glm::dvec3;
using Mat4 = glm::mat4;

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The surface area of a box with extents (ex, ey, ez): T = float, double, or a vector of
// floats lane by lane (the kd-tree builder's SAH uses it on four planes at once).
template <typename T>
T box_area(T ex, T ey, T ez) {
  return 2.0f * (ex * ey + ey * ez + ez * ex);
}

struct Bounds3 {
  Vec3 min{kInfinity};
  Vec3 max{-kInfinity};

  bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  void extend(const Vec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
  void extend(const Bounds3& b) {
    min = glm::min(min, b.min);
    max = glm::max(max, b.max);
  }
  Vec3 extent() const { return max - min; }
  Vec3 center() const { return 0.5f * (min + max); }
  float surface_area() const {
    if (empty()) return 0.0f;
    const Vec3 e = extent();
    return box_area(e.x, e.y, e.z);
  }
  int longest_axis() const {
    const Vec3 e = extent();
    return e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
  }
};

inline Bounds3 intersect(const Bounds3& a, const Bounds3& b) {
  Bounds3 r;
  r.min = glm::max(a.min, b.min);
  r.max = glm::min(a.max, b.max);
  return r;
}

inline bool is_finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The largest coordinate zrak accepts, in any space: |x| <= 1e18. Within it every extent,
// difference and area the kd-tree builder and the kernels compute stays finite in float
// (2e18 wide, 4e36 square: below FLT_MAX ≈ 3.4e38); a scene that needs more is out of
// float's precision anyway. Loaders refuse vertices beyond it with the file and vertex.
constexpr float kMaxCoordinate = 1e18f;
inline bool within_coordinate_limit(const Vec3& v) {
  return std::fabs(v.x) <= kMaxCoordinate && std::fabs(v.y) <= kMaxCoordinate && std::fabs(v.z) <= kMaxCoordinate;
}

// The box around `b`'s eight corners transformed by `m` (empty stays empty), widened by a
// few ulps: the corners were rounded to float, and the box must still hold every point a
// transformed ray can reach inside `b`.
inline Bounds3 transform_bounds(const Bounds3& b, const Mat4& m) {
  Bounds3 out;
  if (b.empty()) return out;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner(c & 1 ? b.max.x : b.min.x, c & 2 ? b.max.y : b.min.y, c & 4 ? b.max.z : b.min.z);
    out.extend(Vec3(m * Vec4(corner, 1.0f)));
  }
  const Vec3 pad = 1e-6f * (glm::abs(out.min) + glm::abs(out.max)) + Vec3(1e-30f);
  out.min -= pad;
  out.max += pad;
  return out;
}

}  // namespace zrak
