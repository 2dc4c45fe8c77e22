// Internal to host/accel: the four-lane vectors the kd-tree builder (kdtree_builder.cpp) and
// the triangle clipping (clip_triangle.cpp) compute with, and boxes held as two of them.
//
// GCC and Clang vector extensions: the binning, the binned SAH and the clipping run lane by
// lane with exactly the scalar arithmetic, so the trees are the same bit for bit whichever
// path computed a number.
#pragma once

#include <cstdint>

#include "host/core/math.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace zrak::kd {

typedef float F4 __attribute__((vector_size(16)));
typedef int32_t I4 __attribute__((vector_size(16)));
inline F4 splat(float x) { return F4{x, x, x, x}; }

// Lane by lane: min(a, b) = b < a ? b : a and max(a, b) = a < b ? b : a, as glm's (one
// instruction each on SSE, where the compiler would otherwise blend with masks).
inline F4 min(F4 a, F4 b) {
#if defined(__SSE__)
  return __builtin_ia32_minps(b, a);  // minps(x, y) = x < y ? x : y
#else
  return b < a ? b : a;
#endif
}
inline F4 max(F4 a, F4 b) {
#if defined(__SSE__)
  return __builtin_ia32_maxps(b, a);  // maxps(x, y) = x > y ? x : y
#else
  return a < b ? b : a;
#endif
}
// Lane i: the sum of lanes 0 … i (an inclusive prefix sum).
inline I4 prefix_sum(I4 x) {
#if defined(__SSE2__)
  x += reinterpret_cast<I4>(_mm_slli_si128(reinterpret_cast<__m128i>(x), 4));
  x += reinterpret_cast<I4>(_mm_slli_si128(reinterpret_cast<__m128i>(x), 8));
#else
  x[1] += x[0];
  x[2] += x[1];
  x[3] += x[2];
#endif
  return x;
}
// The last lane in every lane.
inline I4 broadcast_last(I4 x) {
#if defined(__SSE2__)
  return reinterpret_cast<I4>(_mm_shuffle_epi32(reinterpret_cast<__m128i>(x), 0xFF));
#else
  return I4{x[3], x[3], x[3], x[3]};
#endif
}

// Bit i set where lane i of a comparison mask is.
inline int mask_bits(I4 m) {
#if defined(__SSE__)
  return __builtin_ia32_movmskps(reinterpret_cast<F4>(m));
#else
  return (m[0] & 1) | (m[1] & 2) | (m[2] & 4) | (m[3] & 8);
#endif
}

// Whether any lane of a comparison mask is set.
inline bool any(I4 m) {
#if defined(__SSE__)
  return __builtin_ia32_movmskps(reinterpret_cast<F4>(m)) != 0;
#else
  return (m[0] | m[1] | m[2] | m[3]) != 0;
#endif
}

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
