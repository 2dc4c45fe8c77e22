/* intersect_closest_masked and intersect_filtered: intersect_closest and intersect_any for
 * scenes with surfaces a ray may pass (kernels/lib/nonopaque.cl): alpha-MASK cut-outs, and for
 * filtered shadows transmitting surfaces. The renderer takes them only for such scenes; every
 * other scene runs the two plain kernels, as fast as ever.
 * Reads:  as intersect_closest / intersect_any, and shade_surface's shading data (positions,
 *         uvs, triangles, spheres, the material per primitive, materials, textures).
 * Writes: intersect_closest_masked: hits[count], the closest hit that is no cut-out.
 *         intersect_filtered: occluded[count] (1: no light gets through) and, where some but not
 *         all does, shadow_info[i].contribution scaled by the fraction (zk_transmittance);
 *         `transmission` 0 ("shadows": "opaque"): every surface but a cut-out blocks.
 * Work:   one work item per ZK_PACKET_WIDTH rays: the packet traversal first, then each lane
 *         whose hit is a cut-out (or passable) goes on alone with the one-ray traversal.
 * Next stage: shading (closest), accumulate (filtered). */
__kernel void intersect_closest_masked(__global const DevRay* rays, __global DevHit* hits, uint count,
                                       __global const DevTlasNode* tlas, __global const DevInstance* instances,
                                       __global const DevKdNode* nodes, __global const DevPrimitive* leaves,
                                       uint ordered, __global const uint* order, uint collect_stats,
                                       __global ulong* lane_stats, ZK_SURFACE_ARGS) {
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
    const uint i = ordered ? order[first + l] : first + l;
    DevHit out;
    out.t = t[l], out.id = id[l], out.u = u[l], out.v = v[l];
    hits[i] = zk_closest_present(ZK_SURFACE_PASS, tlas, instances, nodes, leaves, rays[i], out);
  }
  zk_add_lane_stats(collect_stats, lane_stats, &stats);
#else
  const uint g = get_global_id(0);
  if (g >= count) return;
  const uint i = ordered ? order[g] : g;
  const DevRay ray = rays[i];
  hits[i] = zk_closest_present(ZK_SURFACE_PASS, tlas, instances, nodes, leaves, ray,
                               zk_scene_traverse(tlas, instances, nodes, leaves, ray, 0));
#endif
}

/* The fraction through ray i, given its any hit; writes occluded[i] and scales the ray's
 * contribution. */
inline void zk_filter_shadow(ZK_SURFACE_ARGS, __global const DevTlasNode* tlas, __global const DevInstance* instances,
                             __global const DevKdNode* nodes, __global const DevPrimitive* leaves,
                             __global const DevRay* rays, __global uint* occluded, __global DevShadowInfo* shadow_info,
                             uint i, DevHit first, uint transmission) {
  const float3 f = zk_transmittance(ZK_SURFACE_PASS, tlas, instances, nodes, leaves, rays[i], first, transmission);
  const int blocked = !(f.x > 0.0f || f.y > 0.0f || f.z > 0.0f);
  occluded[i] = blocked ? 1u : 0u;
  if (!blocked && !(f.x == 1.0f && f.y == 1.0f && f.z == 1.0f)) {
    const float4 c = shadow_info[i].contribution;
    shadow_info[i].contribution = (float4)(c.xyz * f, c.w);
  }
}

__kernel void intersect_filtered(__global const DevRay* rays, __global uint* occluded, uint count,
                                 __global const DevTlasNode* tlas, __global const DevInstance* instances,
                                 __global const DevKdNode* nodes, __global const DevPrimitive* leaves, uint ordered,
                                 __global const uint* order, uint collect_stats, __global ulong* lane_stats,
                                 ZK_SURFACE_ARGS, __global DevShadowInfo* shadow_info, uint transmission) {
#if ZK_PACKET_WIDTH > 1
  const uint first = get_global_id(0) * ZK_PACKET_WIDTH;
  if (first >= count) return;
  const ZkPacket p = zk_load_packet(rays, first, count, ordered, order);
  ZkLaneStats stats = {0u, 0u, 0u};
  const ZkPacketHit h = zk_scene_traverse_packet(tlas, instances, nodes, leaves, &p, 1, &stats);
  float t[ZK_PACKET_WIDTH], u[ZK_PACKET_WIDTH], v[ZK_PACKET_WIDTH];
  uint id[ZK_PACKET_WIDTH];
  zk_pstore(h.t, 0, t), zk_pstore(h.u, 0, u), zk_pstore(h.v, 0, v), zk_pstore(h.id, 0, id);
  for (uint l = 0; l < ZK_PACKET_WIDTH && first + l < count; ++l) {
    DevHit any;
    any.t = t[l], any.id = id[l], any.u = u[l], any.v = v[l];
    zk_filter_shadow(ZK_SURFACE_PASS, tlas, instances, nodes, leaves, rays, occluded, shadow_info,
                     ordered ? order[first + l] : first + l, any, transmission);
  }
  zk_add_lane_stats(collect_stats, lane_stats, &stats);
#else
  const uint g = get_global_id(0);
  if (g >= count) return;
  const uint i = ordered ? order[g] : g;
  zk_filter_shadow(ZK_SURFACE_PASS, tlas, instances, nodes, leaves, rays, occluded, shadow_info, i,
                   zk_scene_traverse(tlas, instances, nodes, leaves, rays[i], 1), transmission);
#endif
}
