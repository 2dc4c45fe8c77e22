// Internal to host/accel: the four-lane vectors the kd-tree builder (kdtree_builder.cpp) and
// the triangle clipping (clip_triangle.cpp) compute with, and boxes held as two of them.
//
// GCC and Clang vector extensions: the binning, the binned SAH and the clipping run lane by
// lane with exactly the scalar arithmetic, so the trees are the same bit for bit whichever
// path computed a number.
#pragma once

#include <cstdint>

#include "host/core/math.h"

namespace zrak::kd {

typedef float F4 __attribute__((vector_size(16)));
typedef int32_t I4 __attribute__((vector_size(16)));
inline F4 splat(float x) { return F4{x, x, x, x}; }

// A box as two vectors (x, y, z, 0), with Bounds3's operations lane by lane, bit for bit:
// glm::min(x, y) is y < x ? y : x and glm::max(x, y) is x < y ? y : x.
struct BoxV {
  F4 lo, hi;
};
inline BoxV to_v(const Bounds3& b) {
  return {F4{b.min.x, b.min.y, b.min.z, 0.0f}, F4{b.max.x, b.max.y, b.max.z, 0.0f}};
}
inline Bounds3 to_bounds(const BoxV& b) {
  Bounds3 r;
  r.min = Vec3(b.lo[0], b.lo[1], b.lo[2]);
  r.max = Vec3(b.hi[0], b.hi[1], b.hi[2]);
  return r;
}
inline BoxV intersect(const BoxV& a, const BoxV& b) { return {a.lo < b.lo ? b.lo : a.lo, b.hi < a.hi ? b.hi : a.hi}; }
inline bool is_empty(const BoxV& b) {
  const I4 m = b.lo > b.hi;
  return (m[0] | m[1] | m[2]) != 0;
}
inline BoxV empty_box() { return {splat(kInfinity), splat(-kInfinity)}; }

}  // namespace zrak::kd
