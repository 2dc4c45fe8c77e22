// Internal to host/accel: the "perfect split" clipping of the kd-tree builder
// (kdtree_builder.cpp) — Sutherland–Hodgman clipping of a triangle to a box, in F4 lanes.
// The public form, clip_triangle_bounds, is declared in kdtree.h.
#pragma once

#include "host/accel/kd_simd.h"
#include "host/core/math.h"

namespace zrak::kd {

// A triangle's vertices, copied out of the mesh once: clipping fetches them with one load.
struct TriVerts {
  Vec3 v[3];
};

// The bounds of triangle t clipped to box1 and to box2 (empty boxes where it misses), as
// clip_triangle_bounds gives them: the planes the two boxes share before the first that
// differs are applied once (the children of a split share all planes of the axes before
// the split axis).
void clip_triangle_pair(const TriVerts& t, const BoxV& box1, const BoxV& box2, BoxV& r1, BoxV& r2);

}  // namespace zrak::kd
