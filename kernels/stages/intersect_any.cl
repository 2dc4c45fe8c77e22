/* intersect_any — whether anything lies on each ray in [tmin, tmax] (shadow rays).
 * Reads:  rays[count], the scene's two levels (as intersect_closest).
 * Writes: occluded[count]: 1 when some primitive is hit, else 0; stops at the first hit.
 *         With `ordered`, rays are traced in the order order[0 … count) (reorder_rays.cl).
 * Work:   one work item per ZK_PACKET_WIDTH rays (1 on GPUs, a SIMD packet on CPUs).
 * Next stage: shading's light accumulation (the renderer) or the caller. */
__kernel void intersect_any(__global const DevRay* rays, __global uint* occluded, uint count,
                            __global const DevTlasNode* tlas, __global const DevInstance* instances,
                            __global const DevKdNode* nodes, __global const DevPrimitive* leaves,
                            uint ordered, __global const uint* order, uint collect_stats,
                            __global ulong* lane_stats) {
#if ZK_PACKET_WIDTH > 1
  const uint first = get_global_id(0) * ZK_PACKET_WIDTH;
  if (first >= count) return;
  const ZkPacket p = zk_load_packet(rays, first, count, ordered, order);
  ZkLaneStats stats = {0u, 0u, 0u};
  const ZkPacketHit h = zk_scene_traverse_packet(tlas, instances, nodes, leaves, &p, 1, &stats);
  uint id[ZK_PACKET_WIDTH];
  zk_pstore(h.id, 0, id);
  for (uint l = 0; l < ZK_PACKET_WIDTH && first + l < count; ++l)
    occluded[ordered ? order[first + l] : first + l] = id[l] != ZK_MISS ? 1u : 0u;
  zk_add_lane_stats(collect_stats, lane_stats, &stats);
#else
  const uint g = get_global_id(0);
  if (g >= count) return;
  const uint i = ordered ? order[g] : g;
  occluded[i] = zk_scene_traverse(tlas, instances, nodes, leaves, rays[i], 1).id != ZK_MISS ? 1u : 0u;
#endif
}
