// Triangle clipping for the kd-tree's perfect splits (Havran 2000, Wald & Havran 2006).
//
// A triangle clipped by 6 planes has at most 9 vertices. The arithmetic is Sutherland–Hodgman's
// with each intersection computed from the edge's first vertex, x = p + (q - p) · dp / (dp - dq),
// and its coordinate on the plane's axis set to the plane exactly, whatever the rounding.
#include "host/accel/clip_triangle.h"

#include <cstdint>
#include <cstring>
#include <utility>

#include "host/accel/kdtree.h"

namespace zrak {
namespace kd {
namespace {

struct Poly {
  F4 v[16];  // x, y, z, 0
};

// The clip planes of a box, in the order they are applied: min x, max x, min y, … max z.
struct Planes {
  float pos[6];
  bool cuts[6];  // whether the triangle reaches beyond the plane (else it cuts nothing)
  Planes(const BoxV& box, const BoxV& whole) {
    const I4 below = whole.lo < box.lo, above = whole.hi > box.hi;
    for (int a = 0; a < 3; ++a) {
      pos[2 * a] = box.lo[a];
      pos[2 * a + 1] = box.hi[a];
      cuts[2 * a] = below[a] != 0;
      cuts[2 * a + 1] = above[a] != 0;
    }
  }
};

// Clips the polygon `in` to the half-space (keep_below ? x[axis] <= pos : x[axis] >= pos).
template <int axis, bool keep_below>
int clip_polygon(const Poly& in, int n, Poly& out, float pos) {
  float d[16];
  bool all_in = true;
  for (int i = 0; i < n; ++i) {
    d[i] = keep_below ? pos - in.v[i][axis] : in.v[i][axis] - pos;
    all_in &= d[i] >= 0.0f;
  }
  if (all_in) return -1;  // the polygon lies inside: it would come out as it went in
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const int j = i + 1 == n ? 0 : i + 1;
    const float dp = d[i], dq = d[j];
    const F4 p = in.v[i];
    if (dp >= 0.0f) out.v[m++] = p;
    if ((dp > 0.0f && dq < 0.0f) || (dp < 0.0f && dq > 0.0f)) {
      F4 x = p + (in.v[j] - p) * splat(dp / (dp - dq));
      x[axis] = pos;  // exactly on the plane
      out.v[m++] = x;
    }
  }
  return m;
}

// The bounds of the polygon's parts x[axis] <= below_max and x[axis] >= above_min: what
// clip_polygon to each and bounds_of would give, bit for bit (the same vertices and
// intersections, extended in the same order), without writing the two polygons.
template <int axis>
void split_bounds(const Poly& in, int n, float below_max, float above_min, BoxV& below, BoxV& above) {
  float db[16], da[16];
  for (int i = 0; i < n; ++i) {
    db[i] = below_max - in.v[i][axis];
    da[i] = in.v[i][axis] - above_min;
  }
  BoxV b = empty_box(), a = empty_box();
  const auto extend = [](BoxV& r, F4 v) {
    r.lo = v < r.lo ? v : r.lo;
    r.hi = r.hi < v ? v : r.hi;
  };
  for (int i = 0; i < n; ++i) {
    const int j = i + 1 == n ? 0 : i + 1;
    const F4 p = in.v[i];
    if (db[i] >= 0.0f) extend(b, p);
    if ((db[i] > 0.0f && db[j] < 0.0f) || (db[i] < 0.0f && db[j] > 0.0f)) {
      F4 x = p + (in.v[j] - p) * splat(db[i] / (db[i] - db[j]));
      x[axis] = below_max;
      extend(b, x);
    }
    if (da[i] >= 0.0f) extend(a, p);
    if ((da[i] > 0.0f && da[j] < 0.0f) || (da[i] < 0.0f && da[j] > 0.0f)) {
      F4 x = p + (in.v[j] - p) * splat(da[i] / (da[i] - da[j]));
      x[axis] = above_min;
      extend(a, x);
    }
  }
  below = b;
  above = a;
}

// Returns -1 when the polygon lies inside the plane (then `out` is not written).
int clip_plane(int k, const Poly& in, int n, Poly& out, float pos) {
  switch (k) {
    case 0: return clip_polygon<0, false>(in, n, out, pos);
    case 1: return clip_polygon<0, true>(in, n, out, pos);
    case 2: return clip_polygon<1, false>(in, n, out, pos);
    case 3: return clip_polygon<1, true>(in, n, out, pos);
    case 4: return clip_polygon<2, false>(in, n, out, pos);
    default: return clip_polygon<2, true>(in, n, out, pos);
  }
}

// Applies planes k_begin … k_end-1 to the polygon in *cur (n vertices), ping-ponging with
// *next; returns the vertex count, *cur pointing at the result.
int clip_planes(const Planes& planes, int k_begin, int k_end, Poly*& cur, Poly*& next, int n) {
  for (int k = k_begin; k < k_end && n > 0; ++k)
    if (planes.cuts[k]) {
      const int m = clip_plane(k, *cur, n, *next, planes.pos[k]);
      if (m < 0) continue;
      n = m;
      std::swap(cur, next);
    }
  return n;
}

// The polygon's bounds (Bounds3::extend vertex by vertex); empty without vertices.
BoxV bounds_of(const Poly& poly, int n) {
  BoxV r = empty_box();
  for (int i = 0; i < n; ++i) {
    const F4 v = poly.v[i];
    r.lo = v < r.lo ? v : r.lo;
    r.hi = r.hi < v ? v : r.hi;
  }
  return r;
}

// The triangle as a polygon, and its bounds (Bounds3::extend by a, b, c).
BoxV start_poly(Poly& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  p.v[0] = F4{a.x, a.y, a.z, 0.0f};
  p.v[1] = F4{b.x, b.y, b.z, 0.0f};
  p.v[2] = F4{c.x, c.y, c.z, 0.0f};
  BoxV whole = empty_box();
  for (int i = 0; i < 3; ++i) {
    whole.lo = p.v[i] < whole.lo ? p.v[i] : whole.lo;
    whole.hi = whole.hi < p.v[i] ? p.v[i] : whole.hi;
  }
  return whole;
}


}  // namespace

void clip_triangle_split(const TriVerts& t, const BoxV& box, int axis, float below_max, float above_min, BoxV& below,
                         BoxV& above) {
  Poly buf0, buf1;
  const BoxV whole = start_poly(buf0, t.v[0], t.v[1], t.v[2]);
  const Planes planes(box, whole);
  Poly *cur = &buf0, *next = &buf1;
  const int n = clip_planes(planes, 0, 6, cur, next, 3);
  if (n <= 0) {
    below = above = empty_box();
    return;
  }
  // The two sides of the split plane from the one clipped polygon, in one pass.
  switch (axis) {
    case 0: return split_bounds<0>(*cur, n, below_max, above_min, below, above);
    case 1: return split_bounds<1>(*cur, n, below_max, above_min, below, above);
    default: return split_bounds<2>(*cur, n, below_max, above_min, below, above);
  }
}

}  // namespace kd

Bounds3 clip_triangle_bounds(const Vec3& a, const Vec3& b, const Vec3& c, const Bounds3& box) {
  using namespace kd;
  // Planes the whole triangle lies inside of cut nothing (nor from any part of it): skipped.
  Poly buf0, buf1;
  const BoxV box_v = to_v(box);
  const Planes planes(box_v, start_poly(buf0, a, b, c));
  Poly *cur = &buf0, *next = &buf1;
  const int n = clip_planes(planes, 0, 6, cur, next, 3);
  return n > 0 ? to_bounds(intersect(bounds_of(*cur, n), box_v)) : Bounds3{};
}

}  // namespace zrak
