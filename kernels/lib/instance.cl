/* Two-level traversal (docs/architecture.md, "Moving content"): the top-level BVH over
 * instances, each instance's ray transformed into its sub-scene's space and traced through that
 * sub-scene's kd-tree. The transformed direction keeps its length, so t is the same in both
 * spaces and the closest hit over all instances is the smallest t. The host reference is
 * host/accel/instances.cpp. */

inline float3 zk_to_object_point(__global const DevInstance* inst, float3 p) {
  return (float3)(dot(inst->object_from_world[0].xyz, p) + inst->object_from_world[0].w,
                  dot(inst->object_from_world[1].xyz, p) + inst->object_from_world[1].w,
                  dot(inst->object_from_world[2].xyz, p) + inst->object_from_world[2].w);
}

inline float3 zk_to_object_vector(__global const DevInstance* inst, float3 v) {
  return (float3)(dot(inst->object_from_world[0].xyz, v), dot(inst->object_from_world[1].xyz, v),
                  dot(inst->object_from_world[2].xyz, v));
}

/* A normal from object to world space: the inverse transpose of world_from_object, i.e.
 * the transpose of object_from_world (not normalised). */
inline float3 zk_normal_to_world(__global const DevInstance* inst, float3 n) {
  return n.x * inst->object_from_world[0].xyz + n.y * inst->object_from_world[1].xyz + n.z * inst->object_from_world[2].xyz;
}

/* A vertex normal in world space, unit length (a zero normal, "none", stays zero). */
inline float3 zk_world_vertex_normal(__global const DevInstance* inst, float3 n) {
  const float3 w = zk_normal_to_world(inst, n);
  return dot(w, w) > 0.0f ? normalize(w) : w;
}

/* The instance a hit id belongs to: the last one whose id_base is <= id. */
inline uint zk_find_instance(__global const DevInstance* instances, uint count, uint id) {
  uint lo = 0, hi = count; /* instances[lo].id_base <= id < instances[hi].id_base */
  while (hi - lo > 1) {
    const uint mid = (lo + hi) / 2;
    if (instances[mid].id_base <= id) lo = mid;
    else hi = mid;
  }
  return lo;
}

inline DevKdInfo zk_instance_kd_info(__global const DevInstance* inst) {
  DevKdInfo info;
  info.bounds_min = inst->bounds_min;
  info.bounds_max = inst->bounds_max;
  return info;
}

/* Whether the ray meets the node's box within [tmin, tmax]; *t_enter is where it does. */
inline int zk_tlas_box(__global const DevTlasNode* node, float3 org, float3 inv_dir, float tmin, float tmax,
                       float* t_enter) {
  float t0 = tmin, t1 = tmax;
  const int hit = zk_clip_to_box(node->bounds_min.xyz, node->bounds_max.xyz, org, inv_dir, &t0, &t1);
  *t_enter = t0;
  return hit;
}

inline DevHit zk_scene_traverse(__global const DevTlasNode* tlas, __global const DevInstance* instances,
                                __global const DevKdNode* nodes, __global const DevPrimitive* leaves, DevRay ray,
                                int any_hit) {
  DevHit best;
  best.t = ray.dir_tmax.w;
  best.id = ZK_MISS;
  best.u = best.v = 0.0f;
  const float3 org = ray.org_tmin.xyz, dir = ray.dir_tmax.xyz;
  const float3 inv_dir = (float3)(1.0f) / dir;
  const float tmin = ray.org_tmin.w;
  uint stack[ZK_TLAS_MAX_DEPTH + 1];
  int top = 0;
  uint index = 0;
  float t_enter;
  /* An empty root (no instance with anything in it) has min > max: nothing to hit. */
  if (tlas->bounds_min.x > tlas->bounds_max.x || !zk_tlas_box(tlas, org, inv_dir, tmin, best.t, &t_enter))
    return best;
  for (;;) {
    __global const DevTlasNode* node = tlas + index;
    const uint count = as_uint(node->bounds_max.w);
    if (count == 0) {
      /* Interior: visit the child the ray enters first; the other if it still may matter. */
      const uint a = index + 1u, b = as_uint(node->bounds_min.w);
      float ta, tb;
      const int hit_a = zk_tlas_box(tlas + a, org, inv_dir, tmin, best.t, &ta);
      const int hit_b = zk_tlas_box(tlas + b, org, inv_dir, tmin, best.t, &tb);
      if (hit_a && hit_b) {
        stack[top++] = ta <= tb ? b : a;
        index = ta <= tb ? a : b;
        continue;
      }
      if (hit_a || hit_b) {
        index = hit_a ? a : b;
        continue;
      }
    } else {
      const uint first = as_uint(node->bounds_min.w);
      for (uint i = first; i < first + count; ++i) {
        __global const DevInstance* inst = instances + i;
        DevRay object_ray;
        object_ray.org_tmin = (float4)(zk_to_object_point(inst, org), tmin);
        object_ray.dir_tmax = (float4)(zk_to_object_vector(inst, dir), best.t);
        const DevHit h = zk_kd_traverse(nodes + inst->node_base, leaves + inst->leaf_base, zk_instance_kd_info(inst), object_ray,
                                        any_hit);
        if (h.id != ZK_MISS && zk_closer(h.t, inst->id_base + h.id, best.t, best.id)) {
          best = h;
          best.id = inst->id_base + h.id;
          if (any_hit) return best;
        }
      }
    }
    /* Pop nodes the closest hit so far has not ruled out. */
    for (;;) {
      if (top == 0) return best;
      index = stack[--top];
      if (zk_tlas_box(tlas + index, org, inv_dir, tmin, best.t, &t_enter)) break;
    }
  }
}

#if ZK_PACKET_WIDTH > 1
/* The same for a packet: a node is visited when any active lane's ray meets its box; each
 * instance gets the whole packet transformed, with every lane's closest hit so far as tmax. */
inline zk_pi zk_tlas_box_packet(__global const DevTlasNode* node, const ZkPacket* p, zk_pf idx, zk_pf idy, zk_pf idz,
                                zk_pf tmax) {
  zk_pf t0 = p->tmin, t1 = tmax;
  zk_clip_slab_packet((node->bounds_min.x - p->ox) * idx, (node->bounds_max.x - p->ox) * idx, &t0, &t1);
  zk_clip_slab_packet((node->bounds_min.y - p->oy) * idy, (node->bounds_max.y - p->oy) * idy, &t0, &t1);
  zk_clip_slab_packet((node->bounds_min.z - p->oz) * idz, (node->bounds_max.z - p->oz) * idz, &t0, &t1);
  return t0 <= t1;
}

inline ZkPacket zk_packet_to_object(__global const DevInstance* inst, const ZkPacket* p, zk_pf tmax) {
  const float4 r0 = inst->object_from_world[0], r1 = inst->object_from_world[1], r2 = inst->object_from_world[2];
  ZkPacket q;
  q.ox = r0.x * p->ox + r0.y * p->oy + r0.z * p->oz + r0.w;
  q.oy = r1.x * p->ox + r1.y * p->oy + r1.z * p->oz + r1.w;
  q.oz = r2.x * p->ox + r2.y * p->oy + r2.z * p->oz + r2.w;
  q.dx = r0.x * p->dx + r0.y * p->dy + r0.z * p->dz;
  q.dy = r1.x * p->dx + r1.y * p->dy + r1.z * p->dz;
  q.dz = r2.x * p->dx + r2.y * p->dy + r2.z * p->dz;
  q.tmin = p->tmin;
  q.tmax = tmax;
  return q;
}

inline ZkPacketHit zk_scene_traverse_packet(__global const DevTlasNode* tlas, __global const DevInstance* instances,
                                            __global const DevKdNode* nodes, __global const DevPrimitive* leaves,
                                            const ZkPacket* p, int any_hit, ZkLaneStats* stats) {
  ZkPacketHit best;
  best.t = p->tmax;
  best.u = best.v = (zk_pf)(0.0f);
  best.id = (zk_pu)(ZK_MISS);
  const zk_pi lanes = p->tmin <= p->tmax;
  const zk_pf idx = 1.0f / p->dx, idy = 1.0f / p->dy, idz = 1.0f / p->dz;
  zk_pi done = ~lanes; /* any hit: lanes with an occluder (or no ray) */
  uint stack[ZK_TLAS_MAX_DEPTH + 1];
  int top = 0;
  uint index = 0;
  if (tlas->bounds_min.x > tlas->bounds_max.x) return best;
  for (;;) {
    __global const DevTlasNode* node = tlas + index;
    if (any(zk_tlas_box_packet(node, p, idx, idy, idz, best.t) & ~done)) {
      const uint count = as_uint(node->bounds_max.w);
      if (count == 0) {
        stack[top++] = as_uint(node->bounds_min.w);
        index = index + 1u;
        continue;
      }
      const uint first = as_uint(node->bounds_min.w);
      for (uint i = first; i < first + count; ++i) {
        __global const DevInstance* inst = instances + i;
        const ZkPacket q = zk_packet_to_object(inst, p, select(best.t, (zk_pf)(-INFINITY), done));
        const ZkPacketHit h = zk_kd_traverse_packet(nodes + inst->node_base, leaves + inst->leaf_base,
                                                    zk_instance_kd_info(inst), &q, any_hit, stats);
        const zk_pu id = h.id + (zk_pu)(inst->id_base);
        const zk_pi m = (h.id != (zk_pu)(ZK_MISS)) & ((h.t < best.t) | (id < best.id)) & ~done;
        best.t = select(best.t, h.t, m);
        best.u = select(best.u, h.u, m);
        best.v = select(best.v, h.v, m);
        best.id = select(best.id, id, m);
        if (any_hit) {
          done |= m;
          if (all(done)) return best;
        }
      }
    }
    if (top == 0) return best;
    index = stack[--top];
  }
}
#endif
