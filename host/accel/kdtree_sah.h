// Internal to host/accel: the surface area heuristic of the kd-tree builder
// (kdtree_builder.cpp), one formula for the exact sweep (a float at a time) and the binned
// planes (four F4 lanes at a time).
//
// Every number is computed as Bounds3::surface_area and the scalar code would compute it, in
// the same order, so a cost comes out the same bit for bit in a lane as in a float.
#pragma once

#include <cstddef>

#include "host/accel/kd_simd.h"
#include "host/accel/kdtree.h"
#include "host/core/math.h"

namespace zrak::kd {

// x in every lane of T (T = float or F4).
template <typename T>
T broadcast(float x);
template <>
inline float broadcast<float>(float x) {
  return x;
}
template <>
inline F4 broadcast<F4>(float x) {
  return splat(x);
}

// SAH costs of the splits of one node: the node's extents and 1 / area computed once, and
// the children's areas bit for bit as Bounds3::surface_area would give them.
struct SahEval {
  float lo[3], hi[3], ext[3];
  float inv_area, traversal_cost, intersect_cost, empty_bonus;

  SahEval(const Bounds3& box, const KdBuildOptions& opt)
      : inv_area(1.0f / box.surface_area()),
        traversal_cost(opt.traversal_cost),
        intersect_cost(opt.intersect_cost),
        empty_bonus(opt.empty_bonus) {
    const Vec3 e = box.extent();
    for (int a = 0; a < 3; ++a) {
      lo[a] = box.min[a];
      hi[a] = box.max[a];
      ext[a] = e[a];
    }
  }

  // The probabilities that a ray through the node meets the child below and above a split
  // at `pos` on `axis` (one split per lane): their areas over the node's. A child that
  // would be empty (the plane outside the node) has no area.
  template <typename T>
  void child_probabilities(int axis, T pos, T& below, T& above) const {
    // One body per axis, so that the extents stay in registers (an array indexed by a
    // run-time axis lives in memory).
    switch (axis) {
      case 0: return child_probabilities_on<0>(pos, below, above);
      case 1: return child_probabilities_on<1>(pos, below, above);
      default: return child_probabilities_on<2>(pos, below, above);
    }
  }

  template <int axis, typename T>
  void child_probabilities_on(T pos, T& below, T& above) const {
    const T lo_t = broadcast<T>(lo[axis]), hi_t = broadcast<T>(hi[axis]);
    const T e0 = broadcast<T>(ext[0]), e1 = broadcast<T>(ext[1]), e2 = broadcast<T>(ext[2]);
    const T b = pos - lo_t, a = hi_t - pos;
    T area_b, area_a;
    if (axis == 0) {
      area_b = box_area(b, e1, e2);
      area_a = box_area(a, e1, e2);
    } else if (axis == 1) {
      area_b = box_area(e0, b, e2);
      area_a = box_area(e0, a, e2);
    } else {
      area_b = box_area(e0, e1, b);
      area_a = box_area(e0, e1, a);
    }
    area_b = lo_t > pos ? T{} : area_b;
    area_a = pos > hi_t ? T{} : area_a;
    below = area_b * inv_area;
    above = area_a * inv_area;
  }

  // The SAH cost of a split whose children are met with probabilities pb and pa and hold nb
  // and na references; `empty` (bool, or an I4 mask) where a child holds none, which earns
  // the empty bonus.
  template <typename T, typename Mask>
  T cost(T pb, T pa, T nb, T na, Mask empty) const {
    const T bonus = empty ? broadcast<T>(empty_bonus) : T{};
    return traversal_cost + intersect_cost * (1.0f - bonus) * (pb * nb + pa * na);
  }

  // The cost of the split at `pos` with the planar references below (nb + planar, na) and
  // above (nb, na + planar); the children's areas are computed once.
  void planar_pair(int axis, float pos, size_t nb, size_t na, size_t planar, float& below, float& above) const {
    float pb, pa;
    child_probabilities(axis, pos, pb, pa);
    const size_t nb1 = nb + planar, na2 = na + planar;
    below = cost(pb, pa, static_cast<float>(nb1), static_cast<float>(na), nb1 == 0 || na == 0);
    above = cost(pb, pa, static_cast<float>(nb), static_cast<float>(na2), nb == 0 || na2 == 0);
  }
};

}  // namespace zrak::kd
