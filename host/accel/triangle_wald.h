// Wald's projection ray/triangle test (Wald 2004, §7.1) on the precomputed 48-byte record
// DevPrimitive (kernels/shared/zrak_shared.h). The host version here is the reference the
// device version (kernels/lib/intersect_triangle.cl) is tested against, line for line.
#pragma once

#include "host/core/math.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

// The record of triangle (a, b, c). A degenerate triangle gets k = 3 and never hits.
DevPrimitive make_tri_accel(const Vec3& a, const Vec3& b, const Vec3& c);

// Hit iff tmin <= t <= tmax and the hit lies inside (barycentrics >= 0, sum <= 1).
// On a hit writes t and the barycentric weights u (vertex b) and v (vertex c).
bool intersect_tri_accel(const DevPrimitive& tri, const Vec3& org, const Vec3& dir, float tmin,
                         float tmax, float& t, float& u, float& v);

inline Vec3 ray_org(const DevRay& r) { return Vec3(r.org_tmin.x, r.org_tmin.y, r.org_tmin.z); }
inline Vec3 ray_dir(const DevRay& r) { return Vec3(r.dir_tmax.x, r.dir_tmax.y, r.dir_tmax.z); }
inline DevRay make_ray(const Vec3& o, const Vec3& d, float tmin, float tmax) {
  DevRay r;
  r.org_tmin = {o.x, o.y, o.z, tmin};
  r.dir_tmax = {d.x, d.y, d.z, tmax};
  return r;
}

}  // namespace zrak
