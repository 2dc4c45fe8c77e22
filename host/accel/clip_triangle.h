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

// A straddling triangle's parts on the two sides of a split: t clipped to `box`, then to
// x[axis] <= below_max (`below`) and to x[axis] >= above_min (`above`); the bounds of each
// part, empty where it has none. Clipping once to the box the two parts share and then to
// one plane each costs about half of clipping to each child's box (the shared planes are
// applied once, whatever the split axis).
void clip_triangle_split(const TriVerts& t, const BoxV& box, int axis, float below_max, float above_min, BoxV& below,
                         BoxV& above);

}  // namespace zrak::kd
