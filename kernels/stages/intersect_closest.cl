/* intersect_closest — the closest hit of each ray.
 * Reads:  rays[count] (DevRay: origin, tmin, direction, tmax), the kd-tree (nodes, leaf
 *         triangle ids, Wald records, bounds).
 * Writes: hits[count] (DevHit: t, triangle id or ZK_MISS, barycentric u, v).
 * Next stage: shading (the renderer) or the caller reading hits (`zrak trace`). */
__kernel void intersect_closest(__global const DevRay* rays, __global DevHit* hits, uint count,
                                __global const DevKdNode* nodes, __global const uint* leaf_triangles,
                                __global const DevTriAccel* tris, DevKdInfo info) {
  const uint i = get_global_id(0);
  if (i >= count) return;
  hits[i] = zk_kd_traverse(nodes, leaf_triangles, tris, info, rays[i], 0);
}
