/* Front-to-back kd-tree traversal with a private stack (pbrt's algorithm; the host
 * reference is host/accel/kdtree_traverse.cpp). The stack has ZK_KD_STACK entries: each level
 * pushes at most one node, so a tree of depth D needs D + 1. By default ZK_KD_MAX_DEPTH + 1,
 * enough for any tree the builder makes; the GPU path's program is built for the scene's
 * deepest tree (RayTracer), since private memory is scarce there (docs/architecture.md,
 * "The GPU path").
 * any_hit != 0 stops at the first hit in [tmin, tmax]. Rays have 0 <= tmin (the host checks):
 * a plane crossed at t < 0 lies behind the whole interval. */
#ifndef ZK_KD_STACK
#define ZK_KD_STACK (ZK_KD_MAX_DEPTH + 1)
#endif

/* Narrows [*tmin, *tmax] to one slab. A NaN (the origin on a face of an axis-parallel
 * ray) fails both comparisons and leaves the interval as it was, as on the host. */
inline void zk_clip_slab(float t0, float t1, float* tmin, float* tmax) {
  if (t0 > t1) {
    const float s = t0;
    t0 = t1;
    t1 = s;
  }
  if (t0 > *tmin) *tmin = t0;
  if (t1 < *tmax) *tmax = t1;
}

/* Clips [*tmin, *tmax] to the ray's overlap with the box; 0 when it misses. */
inline int zk_clip_to_box(float3 bmin, float3 bmax, float3 org, float3 inv_dir, float* tmin, float* tmax) {
  const float3 ta = (bmin - org) * inv_dir;
  const float3 tb = (bmax - org) * inv_dir;
  zk_clip_slab(ta.x, tb.x, tmin, tmax);
  zk_clip_slab(ta.y, tb.y, tmin, tmax);
  zk_clip_slab(ta.z, tb.z, tmin, tmax);
  return *tmin <= *tmax;
}

/* A triangle or a sphere, by the record's kind. */
inline int zk_intersect_primitive(__global const DevPrimitive* p, float3 org, float3 dir, float tmin, float tmax,
                                  float* t, float* u, float* v) {
  return as_uint(p->n.w) == ZK_PRIM_SPHERE ? zk_intersect_sphere(p, org, dir, tmin, tmax, t, u, v)
                                           : zk_intersect_triangle(p, org, dir, tmin, tmax, t, u, v);
}

/* The subtree under node `root`, entered over [tmin, tmax] of the ray (org, dir; tests run
 * over [ray_tmin, hit->t]): updates *hit with any closer hit. zk_kd_traverse starts it at the
 * root; the packet traversal continues a lane on its own with it once few lanes of a packet
 * are left (kdtree_traverse_packet.cl), so both walk a lane's subtree exactly alike. */
inline void zk_kd_walk(__global const DevKdNode* nodes, __global const DevPrimitive* leaf_prims, uint root,
                       float tmin, float tmax, float3 org, float3 dir, float3 inv_dir, float ray_tmin, DevHit* hit,
                       int any_hit) {
  uint stack_node[ZK_KD_STACK];
  float stack_tmin[ZK_KD_STACK], stack_tmax[ZK_KD_STACK];
  int top = 0;
  uint index = root;
  for (;;) {
    if (hit->t < tmin) break; /* the closest hit lies before every node still to visit */
    const DevKdNode node = nodes[index];
    if (!zk_node_is_leaf(node)) {
      /* Order the children along the ray; visit the far one only if the ray reaches it. */
      const uint axis = zk_node_axis(node);
      const float split = zk_node_split(node);
      const float o = zk_axis(org, axis);
      const float t_plane = (split - o) * zk_axis(inv_dir, axis);
      /* An origin on the plane counts as on the side the ray leaves: with t_plane = 0 both
       * sides are visited, so a triangle lying in the plane at t = 0 is still found. */
      const int below_first = o < split || (o == split && zk_axis(dir, axis) > 0.0f);
      const uint above = zk_node_above_child(node);
      const uint first = below_first ? index + 1u : above;
      const uint second = below_first ? above : index + 1u;
      if (isnan(t_plane)) { /* a ray lying in the split plane: both sides, whole interval */
        stack_node[top] = second;
        stack_tmin[top] = tmin;
        stack_tmax[top] = tmax;
        ++top;
        index = first;
      } else if (t_plane > tmax || t_plane < 0.0f) {
        index = first;
      } else if (t_plane < tmin) {
        index = second;
      } else {
        stack_node[top] = second;
        stack_tmin[top] = t_plane;
        stack_tmax[top] = tmax;
        ++top;
        index = first;
        tmax = t_plane;
      }
      continue;
    }
    /* Leaf: test its primitives against the whole ray interval, keep the closest; of hits
     * at the same t the lowest id (zk_closer), so the answer does not depend on the order
     * primitives are tested in. */
    const uint count = zk_node_prim_count(node), offset = zk_node_prim_offset(node);
    for (uint i = 0; i < count; ++i) {
      __global const DevPrimitive* prim = leaf_prims + offset + i;
      const uint id = as_uint(prim->b.w);
      float t, u, v;
      if (zk_intersect_primitive(prim, org, dir, ray_tmin, hit->t, &t, &u, &v) && zk_closer(t, id, hit->t, hit->id)) {
        hit->t = t;
        hit->id = id;
        hit->u = u;
        hit->v = v;
        if (any_hit) return;
      }
    }
    if (top == 0) break;
    --top;
    index = stack_node[top];
    tmin = stack_tmin[top];
    tmax = stack_tmax[top];
  }
}

inline DevHit zk_kd_traverse(__global const DevKdNode* nodes, __global const DevPrimitive* leaf_prims,
                             DevKdInfo info, DevRay ray, int any_hit) {
  DevHit hit;
  hit.t = ray.dir_tmax.w;
  hit.id = ZK_MISS;
  hit.u = 0.0f;
  hit.v = 0.0f;
  const float3 org = ray.org_tmin.xyz, dir = ray.dir_tmax.xyz;
  const float3 inv_dir = (float3)(1.0f) / dir;
  const float ray_tmin = ray.org_tmin.w;
  float tmin = ray_tmin, tmax = ray.dir_tmax.w;
  if (info.bounds_min.x > info.bounds_max.x ||
      !zk_clip_to_box(info.bounds_min.xyz, info.bounds_max.xyz, org, inv_dir, &tmin, &tmax))
    return hit;
  zk_kd_walk(nodes, leaf_prims, 0u, tmin, tmax, org, dir, inv_dir, ray_tmin, &hit, any_hit);
  return hit;
}
