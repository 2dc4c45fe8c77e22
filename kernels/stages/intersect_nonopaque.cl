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
 * Work:   one work item per ZK_PACKET_WIDTH rays (1 on GPUs, a SIMD packet on CPUs). A packet
 *         traces again, together, the lanes whose hit is a cut-out (or for a shadow ray, a
 *         passable surface), each from just past its hit, until none is left; each lane
 *         meets the same hits as the one-ray path, and its answer is the same bit for bit.
 * Next stage: shading (closest), accumulate (filtered). */
#if ZK_PACKET_WIDTH > 1
/* The packet p with lane l's interval [tmin[l], tmax[l]] (tmin = +inf, tmax = -inf: no ray). */
inline ZkPacket zk_packet_interval(const ZkPacket* p, const float* tmin, const float* tmax) {
  ZkPacket q = *p;
  q.tmin = zk_pload(0, tmin);
  q.tmax = zk_pload(0, tmax);
  return q;
}

/* The packet's hits, lane by lane. */
inline void zk_lane_hits(const ZkPacketHit* h, DevHit* out) {
  float t[ZK_PACKET_WIDTH], u[ZK_PACKET_WIDTH], v[ZK_PACKET_WIDTH];
  uint id[ZK_PACKET_WIDTH];
  zk_pstore(h->t, 0, t), zk_pstore(h->u, 0, u), zk_pstore(h->v, 0, v), zk_pstore(h->id, 0, id);
  for (uint l = 0; l < ZK_PACKET_WIDTH; ++l) out[l].t = t[l], out[l].id = id[l], out[l].u = u[l], out[l].v = v[l];
}
#endif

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
  ZkPacketHit h = zk_scene_traverse_packet(tlas, instances, nodes, leaves, &p, 0, &stats);
  DevRay ray[ZK_PACKET_WIDTH];
  DevHit hit[ZK_PACKET_WIDTH];
  zk_lane_hits(&h, hit);
  float tmin[ZK_PACKET_WIDTH], tmax[ZK_PACKET_WIDTH];
  int going = 0; /* lanes to trace again past a cut-out */
  for (uint l = 0; l < ZK_PACKET_WIDTH; ++l) {
    tmin[l] = INFINITY, tmax[l] = -INFINITY;
    if (first + l >= count) continue;
    const uint i = ordered ? order[first + l] : first + l;
    ray[l] = rays[i];
    if (zk_pass_cut_out(ZK_SURFACE_PASS, instances, &ray[l], &hit[l])) {
      tmin[l] = ray[l].org_tmin.w, tmax[l] = ray[l].dir_tmax.w;
      ++going;
    } else {
      hits[i] = hit[l];
    }
  }
  while (going > 0) {
    const ZkPacket q = zk_packet_interval(&p, tmin, tmax);
    h = zk_scene_traverse_packet(tlas, instances, nodes, leaves, &q, 0, &stats);
    zk_lane_hits(&h, hit);
    going = 0;
    for (uint l = 0; l < ZK_PACKET_WIDTH; ++l) {
      if (!(tmin[l] <= tmax[l])) continue;
      if (zk_pass_cut_out(ZK_SURFACE_PASS, instances, &ray[l], &hit[l])) {
        tmin[l] = ray[l].org_tmin.w;
        ++going;
      } else {
        hits[ordered ? order[first + l] : first + l] = hit[l];
        tmin[l] = INFINITY, tmax[l] = -INFINITY;
      }
    }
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

/* Ray i's answer: occluded[i] (1: no light through) and its contribution scaled by `f`. */
inline void zk_store_shadow(__global uint* occluded, __global DevShadowInfo* shadow_info, uint i, float3 f) {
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
  /* Any hit first: most lanes are free or blocked by an opaque surface. */
  ZkPacketHit h = zk_scene_traverse_packet(tlas, instances, nodes, leaves, &p, 1, &stats);
  DevRay ray[ZK_PACKET_WIDTH];
  DevHit hit[ZK_PACKET_WIDTH];
  zk_lane_hits(&h, hit);
  ZkShadowWalk walk[ZK_PACKET_WIDTH];
  float tmin[ZK_PACKET_WIDTH], tmax[ZK_PACKET_WIDTH];
  int going = 0; /* lanes walking through what they pass, hit by hit */
  for (uint l = 0; l < ZK_PACKET_WIDTH; ++l) {
    tmin[l] = INFINITY, tmax[l] = -INFINITY;
    if (first + l >= count) continue;
    const uint i = ordered ? order[first + l] : first + l;
    ray[l] = rays[i];
    float3 f;
    if (zk_shadow_needs_walk(ZK_SURFACE_PASS, instances, ray[l], hit[l], transmission, &f)) {
      walk[l] = zk_walk_start(ray[l]);
      tmin[l] = ray[l].org_tmin.w, tmax[l] = ray[l].dir_tmax.w;
      ++going;
    } else {
      zk_store_shadow(occluded, shadow_info, i, f);
    }
  }
  while (going > 0) {
    const ZkPacket q = zk_packet_interval(&p, tmin, tmax);
    h = zk_scene_traverse_packet(tlas, instances, nodes, leaves, &q, 0, &stats);
    zk_lane_hits(&h, hit);
    going = 0;
    for (uint l = 0; l < ZK_PACKET_WIDTH; ++l) {
      if (!(tmin[l] <= tmax[l])) continue;
      if (zk_walk_step(ZK_SURFACE_PASS, instances, &walk[l], &ray[l], hit[l], transmission)) {
        tmin[l] = ray[l].org_tmin.w;
        ++going;
      } else {
        zk_store_shadow(occluded, shadow_info, ordered ? order[first + l] : first + l, walk[l].trans);
        tmin[l] = INFINITY, tmax[l] = -INFINITY;
      }
    }
  }
  zk_add_lane_stats(collect_stats, lane_stats, &stats);
#else
  const uint g = get_global_id(0);
  if (g >= count) return;
  const uint i = ordered ? order[g] : g;
  const DevRay ray = rays[i];
  zk_store_shadow(occluded, shadow_info, i,
                  zk_transmittance(ZK_SURFACE_PASS, tlas, instances, nodes, leaves, ray,
                                   zk_scene_traverse(tlas, instances, nodes, leaves, ray, 1), transmission));
#endif
}
