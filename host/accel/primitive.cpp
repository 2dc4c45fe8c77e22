#include "host/accel/primitive.h"

#include <cmath>

namespace zrak {
namespace {
// Written out, in this order, so the device (kernels/lib/intersect_sphere.cl) does the same.
float dot3(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
}  // namespace

DevPrimitive make_sphere_primitive(const Sphere3& s) {
  DevPrimitive p{};
  p.n = {s.center.x, s.center.y, s.center.z, ZK_AS_FLOAT(ZK_PRIM_SPHERE)};
  p.b = {s.radius, s.radius * s.radius, 0.0f, 0.0f};
  return p;
}

bool intersect_sphere_primitive(const DevPrimitive& s, const Vec3& org, const Vec3& dir, float tmin, float tmax,
                                float& t_out, float& u_out, float& v_out) {
  const Vec3 oc(org.x - s.n.x, org.y - s.n.y, org.z - s.n.z);
  const float r2 = s.b.y;
  const float a = dot3(dir, dir);
  const float b = dot3(oc, dir);  // half the linear coefficient
  // The vector from the centre to the ray's closest point: its length decides the hit
  // without the cancellation of b² - a·c.
  const float f = b / a;
  const Vec3 l(oc.x - f * dir.x, oc.y - f * dir.y, oc.z - f * dir.z);
  const float disc = r2 - dot3(l, l);
  if (!(disc >= 0.0f)) return false;
  const float c = dot3(oc, oc) - r2;
  const float q = -b - std::copysign(std::sqrt(a * disc), b);
  const float t0 = c / q, t1 = q / a;
  const float near = std::fmin(t0, t1), far = std::fmax(t0, t1);
  float t;
  if (near >= tmin && near <= tmax) t = near;
  else if (far >= tmin && far <= tmax) t = far;
  else return false;
  t_out = t;
  u_out = 0.0f;
  v_out = 0.0f;
  return true;
}

std::vector<DevPrimitive> flatten_primitives(const Mesh& mesh, const std::vector<Sphere3>& spheres) {
  std::vector<DevPrimitive> out;
  out.reserve(mesh.triangle_count() + spheres.size());
  for (size_t i = 0; i < mesh.triangle_count(); ++i)
    out.push_back(make_tri_accel(mesh.vertex(i, 0), mesh.vertex(i, 1), mesh.vertex(i, 2)));
  for (const Sphere3& s : spheres) out.push_back(make_sphere_primitive(s));
  return out;
}

}  // namespace zrak
