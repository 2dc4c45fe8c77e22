#include "host/accel/triangle_wald.h"

#include <cmath>

namespace zrak {

DevPrimitive make_tri_accel(const Vec3& a, const Vec3& b, const Vec3& c) {
  DevPrimitive r{};
  // Precompute in double: the record is built once, and rounding here would move edges.
  const DVec3 A(a), B(b), C(c);
  const DVec3 e1 = B - A, e2 = C - A;  // edges to vertex 1 (weight u) and vertex 2 (weight v)
  const DVec3 n = glm::cross(e1, e2);
  const DVec3 an = glm::abs(n);
  const int k = an.x >= an.y && an.x >= an.z ? 0 : (an.y >= an.z ? 1 : 2);
  const int u = (k + 1) % 3, v = (k + 2) % 3;
  // In the (u, v) projection, det = twice the signed projected area.
  const double det = e1[u] * e2[v] - e1[v] * e2[u];
  if (n[k] == 0.0 || det == 0.0 || !std::isfinite(det)) {
    r.n = {0.0f, 0.0f, 0.0f, ZK_AS_FLOAT(3u)};  // degenerate: k = 3, never hits
    return r;
  }
  r.n = {static_cast<float>(n[u] / n[k]), static_cast<float>(n[v] / n[k]),
         static_cast<float>(glm::dot(n, A) / n[k]), ZK_AS_FLOAT(static_cast<zk_u32>(k))};
  // beta (weight of B) = ((hu - Au) e2v - (hv - Av) e2u) / det
  r.b = {static_cast<float>(e2[v] / det), static_cast<float>(-e2[u] / det),
         static_cast<float>((A[v] * e2[u] - A[u] * e2[v]) / det), 0.0f};
  // gamma (weight of C) = ((hv - Av) e1u - (hu - Au) e1v) / det
  r.c = {static_cast<float>(-e1[v] / det), static_cast<float>(e1[u] / det),
         static_cast<float>((A[u] * e1[v] - A[v] * e1[u]) / det), 0.0f};
  return r;
}

bool intersect_tri_accel(const DevPrimitive& tri, const Vec3& org, const Vec3& dir, float tmin, float tmax,
                         float& t_out, float& u_out, float& v_out) {
  const zk_u32 k = ZK_AS_U32(tri.n.w);
  if (k > 2) return false;
  const zk_u32 u = (k + 1) % 3, v = (k + 2) % 3;
  const float denom = dir[k] + tri.n.x * dir[u] + tri.n.y * dir[v];
  const float t = (tri.n.z - org[k] - tri.n.x * org[u] - tri.n.y * org[v]) / denom;
  if (!(t >= tmin && t <= tmax)) return false;  // also rejects NaN (ray in the plane)
  const float hu = org[u] + t * dir[u];
  const float hv = org[v] + t * dir[v];
  const float beta = hu * tri.b.x + hv * tri.b.y + tri.b.z;
  if (!(beta >= 0.0f)) return false;
  const float gamma = hu * tri.c.x + hv * tri.c.y + tri.c.z;
  if (!(gamma >= 0.0f) || beta + gamma > 1.0f) return false;
  t_out = t;
  u_out = beta;
  v_out = gamma;
  return true;
}

}  // namespace zrak
