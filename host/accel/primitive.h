// The kd-tree's primitives (DevPrimitive, kernels/shared/zrak_shared.h): triangles as Wald's
// records (triangle_wald.h) and spheres. The host versions here are the references the
// device versions (kernels/lib/intersect_*.cl) follow operation for operation.
#pragma once

#include "host/accel/triangle_wald.h"
#include "host/core/math.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

struct Sphere3 {
  Vec3 center{0.0f};
  float radius = 1.0f;
};

DevPrimitive make_sphere_primitive(const Sphere3& sphere);

// The nearer of the ray's two crossings with the sphere's surface that lies in [tmin, tmax]
// (from inside, the far one). Robust form of Haines et al., "Precision Improvements for
// Ray/Sphere Intersection" (Ray Tracing Gems, 2019). u = v = 0 on a hit.
bool intersect_sphere_primitive(const DevPrimitive& sphere, const Vec3& org, const Vec3& dir, float tmin,
                                float tmax, float& t, float& u, float& v);

// Either kind, by the record's k.
inline bool intersect_primitive(const DevPrimitive& p, const Vec3& org, const Vec3& dir, float tmin, float tmax,
                                float& t, float& u, float& v) {
  return ZK_AS_U32(p.n.w) == ZK_PRIM_SPHERE ? intersect_sphere_primitive(p, org, dir, tmin, tmax, t, u, v)
                                            : intersect_tri_accel(p, org, dir, tmin, tmax, t, u, v);
}

}  // namespace zrak
