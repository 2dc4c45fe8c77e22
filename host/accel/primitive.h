// The kd-tree's primitives (DevPrimitive, kernels/shared/zrak_shared.h): triangles as Wald's
// records (triangle_wald.h) and spheres. The host versions here are the references the
// device versions (kernels/lib/intersect_*.cl) follow operation for operation.
#pragma once

#include <vector>

#include "host/accel/triangle_wald.h"
#include "host/core/math.h"
#include "host/scene/mesh.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

DevPrimitive make_sphere_primitive(const Sphere3& sphere);

// The record of every primitive, indexed by id: the mesh's triangles (Wald's records;
// degenerate ones never hit), then the spheres. The kd-tree's host traversal and the
// device (in leaf order, flatten_leaf_primitives) read these records.
std::vector<DevPrimitive> flatten_primitives(const Mesh& mesh, const std::vector<Sphere3>& spheres = {});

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
