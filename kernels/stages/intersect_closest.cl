/* intersect_closest — the closest hit of each ray.
 * Reads:  rays[count] (DevRay: origin, tmin, direction, tmax); the scene's two levels: the
 *         instance BVH, the instances, every sub-scene's kd-tree nodes and Wald records.
 * Writes: hits[count] (DevHit: t, instanced primitive id or ZK_MISS, barycentric u, v).
 *         With `ordered`, rays are traced in the order order[0 … count) (reorder_rays.cl);
 *         each hit still lands at its ray's index.
 * Work:   one work item per ZK_PACKET_WIDTH rays (1 on GPUs, a SIMD packet on CPUs).
 * Next stage: shading (the renderer) or the caller reading hits (`zrak trace`). */
__kernel void intersect_closest(__global const DevRay* rays, __global DevHit* hits, uint count,
                                __global const DevTlasNode* tlas, __global const DevInstance* instances,
                                __global const DevKdNode* nodes, __global const DevPrimitive* leaves,
                                uint ordered, __global const uint* order, uint collect_stats,
                                __global ulong* lane_stats) {
#if ZK_PACKET_WIDTH > 1
  const uint first = get_global_id(0) * ZK_PACKET_WIDTH;
  if (first >= count) return;
  const ZkPacket p = zk_load_packet(rays, first, count, ordered, order);
  ZkLaneStats stats = {0u, 0u, 0u};
  const ZkPacketHit h = zk_scene_traverse_packet(tlas, instances, nodes, leaves, &p, 0, &stats);
  float t[ZK_PACKET_WIDTH], u[ZK_PACKET_WIDTH], v[ZK_PACKET_WIDTH];
  uint id[ZK_PACKET_WIDTH];
  zk_pstore(h.t, 0, t), zk_pstore(h.u, 0, u), zk_pstore(h.v, 0, v), zk_pstore(h.id, 0, id);
  for (uint l = 0; l < ZK_PACKET_WIDTH && first + l < count; ++l) {
    DevHit out;
    out.t = t[l], out.id = id[l], out.u = u[l], out.v = v[l];
    hits[ordered ? order[first + l] : first + l] = out;
  }
  zk_add_lane_stats(collect_stats, lane_stats, &stats);
#else
  const uint g = get_global_id(0);
  if (g >= count) return;
  const uint i = ordered ? order[g] : g;
  hits[i] = zk_scene_traverse(tlas, instances, nodes, leaves, rays[i], 0);
#endif
}
