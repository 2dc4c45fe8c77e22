/* The sphere test on a DevPrimitive with k = ZK_PRIM_SPHERE, operation for operation the host
 * reference host/accel/primitive.cpp (Haines et al., Ray Tracing Gems 2019, ch. 7): the
 * nearer crossing in [tmin, tmax], the far one from inside; u = v = 0. */
inline float zk_dot3(float3 a, float3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

inline int zk_intersect_sphere(__global const DevPrimitive* s, float3 org, float3 dir, float tmin, float tmax,
                               float* t_out, float* u_out, float* v_out) {
  const float4 n = s->n, b4 = s->b;
  const float3 oc = org - n.xyz;
  const float r2 = b4.y;
  const float a = zk_dot3(dir, dir);
  const float b = zk_dot3(oc, dir);
  const float f = b / a;
  const float3 l = oc - f * dir;
  const float disc = r2 - zk_dot3(l, l);
  if (!(disc >= 0.0f)) return 0;
  const float c = zk_dot3(oc, oc) - r2;
  const float q = -b - copysign(sqrt(a * disc), b);
  const float t0 = c / q, t1 = q / a;
  const float near = fmin(t0, t1), far = fmax(t0, t1);
  float t;
  if (near >= tmin && near <= tmax) t = near;
  else if (far >= tmin && far <= tmax) t = far;
  else return 0;
  *t_out = t;
  *u_out = 0.0f;
  *v_out = 0.0f;
  return 1;
}
