/* intersect_any — whether anything lies on each ray in [tmin, tmax] (shadow rays).
 * Reads:  rays[count], the kd-tree (as intersect_closest).
 * Writes: occluded[count]: 1 when some triangle is hit, else 0; stops at the first hit.
 * Next stage: shading's light accumulation (the renderer) or the caller. */
__kernel void intersect_any(__global const DevRay* rays, __global uint* occluded, uint count,
                            __global const DevKdNode* nodes, __global const uint* leaf_triangles,
                            __global const DevTriAccel* tris, DevKdInfo info) {
  const uint i = get_global_id(0);
  if (i >= count) return;
  occluded[i] = zk_kd_traverse(nodes, leaf_triangles, tris, info, rays[i], 1).id != ZK_MISS ? 1u : 0u;
}
