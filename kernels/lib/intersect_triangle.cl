/* Wald's projection test on the precomputed record (kernels/shared/zrak_shared.h,
 * DevPrimitive). The host reference is host/accel/triangle_wald.cpp; keep them in step.
 * Hit iff tmin <= t <= tmax and the point is inside; writes t and the barycentric weights
 * u (vertex 1) and v (vertex 2). */
inline int zk_intersect_triangle(__global const DevPrimitive* tri, float3 org, float3 dir, float tmin,
                                 float tmax, float* t_out, float* u_out, float* v_out) {
  const float4 n = tri->n;
  const uint k = as_uint(n.w);
  if (k > 2u) return 0; /* degenerate */
  const uint u = k == 2u ? 0u : k + 1u;
  const uint v = k == 0u ? 2u : k - 1u;
  const float ok = zk_axis(org, k), ou = zk_axis(org, u), ov = zk_axis(org, v);
  const float dk = zk_axis(dir, k), du = zk_axis(dir, u), dv = zk_axis(dir, v);
  const float denom = dk + n.x * du + n.y * dv;
  const float t = (n.z - ok - n.x * ou - n.y * ov) / denom;
  if (!(t >= tmin && t <= tmax)) return 0; /* also rejects NaN: a ray in the plane */
  const float hu = ou + t * du;
  const float hv = ov + t * dv;
  const float4 b = tri->b;
  const float beta = hu * b.x + hv * b.y + b.z;
  if (!(beta >= 0.0f)) return 0;
  const float4 c = tri->c;
  const float gamma = hu * c.x + hv * c.y + c.z;
  if (!(gamma >= 0.0f) || beta + gamma > 1.0f) return 0;
  *t_out = t;
  *u_out = beta;
  *v_out = gamma;
  return 1;
}
