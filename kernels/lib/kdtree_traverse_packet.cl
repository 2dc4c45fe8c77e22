/* Packet traversal for CPU devices: one work item traces ZK_PACKET_WIDTH rays at once in
 * SIMD vectors (Wald 2001, the kernel of "Interactive Rendering with Coherent Ray
 * Tracing"). On a CPU OpenCL driver a work item is one SIMD thread; a packet of 16 rays in
 * float16 fills an AVX-512 register (two AVX2 ones), and every node and primitive record is
 * loaded once for all of them. GPUs already run rays in SIMD across work items and use the
 * one-ray traversal of kdtree_traverse.cl (ZK_PACKET_WIDTH = 1).
 *
 * Per lane this computes exactly what zk_kd_traverse computes: the same node intervals, the
 * same primitive arithmetic, and a leaf's primitives tested only for the lanes whose own
 * interval reaches it. A packet visits the child below a split first when any of its active
 * rays meets it first; a lane that would have gone the other way still gets its exact
 * interval for each child and visits the same leaves, in another order. With ties broken by
 * id (zk_closer) the closest hit does not depend on that order, so only the speed, never the
 * answer, depends on the packet a ray is in (tested: the renderer's frames are the same bit
 * for bit at packet widths 1 and 16). */
#if ZK_PACKET_WIDTH > 1

#if ZK_PACKET_WIDTH == 16
typedef float16 zk_pf;
typedef int16 zk_pi;
typedef uint16 zk_pu;
#define zk_pload vload16
#define zk_pstore vstore16
#elif ZK_PACKET_WIDTH == 8
typedef float8 zk_pf;
typedef int8 zk_pi;
typedef uint8 zk_pu;
#define zk_pload vload8
#define zk_pstore vstore8
#else
#error "ZK_PACKET_WIDTH must be 1, 8 or 16"
#endif

/* Rays first .. first + ZK_PACKET_WIDTH - 1 (of the queue, or of `order` when `ordered`) as
 * vectors; lanes past `count` get an empty interval (tmin = +inf, tmax = -inf) and so never
 * hit anything. */
typedef struct ZkPacket {
  zk_pf ox, oy, oz, dx, dy, dz, tmin, tmax;
} ZkPacket;

typedef struct ZkPacketHit {
  zk_pf t, u, v;
  zk_pu id;
} ZkPacketHit;

inline zk_pf zk_pick(uint axis, zk_pf x, zk_pf y, zk_pf z) { return axis == 0 ? x : (axis == 1 ? y : z); }

inline ZkPacket zk_load_packet(__global const DevRay* rays, uint first, uint count, uint ordered,
                               __global const uint* order) {
  float c[8][ZK_PACKET_WIDTH];
  for (uint l = 0; l < ZK_PACKET_WIDTH; ++l) {
    const uint i = first + l;
    if (i < count) {
      const DevRay r = rays[ordered ? order[i] : i];
      c[0][l] = r.org_tmin.x, c[1][l] = r.org_tmin.y, c[2][l] = r.org_tmin.z, c[3][l] = r.org_tmin.w;
      c[4][l] = r.dir_tmax.x, c[5][l] = r.dir_tmax.y, c[6][l] = r.dir_tmax.z, c[7][l] = r.dir_tmax.w;
    } else {
      c[0][l] = c[1][l] = c[2][l] = 0.0f;
      c[4][l] = c[5][l] = c[6][l] = 1.0f;
      c[3][l] = INFINITY;
      c[7][l] = -INFINITY;
    }
  }
  ZkPacket p;
  p.ox = zk_pload(0, c[0]), p.oy = zk_pload(0, c[1]), p.oz = zk_pload(0, c[2]), p.tmin = zk_pload(0, c[3]);
  p.dx = zk_pload(0, c[4]), p.dy = zk_pload(0, c[5]), p.dz = zk_pload(0, c[6]), p.tmax = zk_pload(0, c[7]);
  return p;
}

/* One slab of the box test, per lane as zk_clip_slab: a NaN leaves the interval as it was. */
inline void zk_clip_slab_packet(zk_pf ta, zk_pf tb, zk_pf* tmin, zk_pf* tmax) {
  const zk_pi swap = ta > tb;
  const zk_pf lo = select(ta, tb, swap), hi = select(tb, ta, swap);
  *tmin = select(*tmin, lo, lo > *tmin);
  *tmax = select(*tmax, hi, hi < *tmax);
}

/* Wald's test (zk_intersect_triangle) for the lanes in `active`; updates those it hits closer
 * (zk_closer: nearer, or as near with a lower id). */
inline zk_pi zk_intersect_triangle_packet(__global const DevPrimitive* tri, const ZkPacket* p, zk_pi active,
                                          ZkPacketHit* hit) {
  const float4 n = tri->n;
  const uint k = as_uint(n.w);
  if (k > 2u) return (zk_pi)(0);
  const uint u = k == 2u ? 0u : k + 1u;
  const uint v = k == 0u ? 2u : k - 1u;
  const zk_pf ok = zk_pick(k, p->ox, p->oy, p->oz), ou = zk_pick(u, p->ox, p->oy, p->oz), ov = zk_pick(v, p->ox, p->oy, p->oz);
  const zk_pf dk = zk_pick(k, p->dx, p->dy, p->dz), du = zk_pick(u, p->dx, p->dy, p->dz), dv = zk_pick(v, p->dx, p->dy, p->dz);
  const zk_pf denom = dk + n.x * du + n.y * dv;
  const zk_pf t = (n.z - ok - n.x * ou - n.y * ov) / denom;
  zk_pi m = active & (t >= p->tmin) & (t <= hit->t);
  if (!any(m)) return m;
  const zk_pf hu = ou + t * du;
  const zk_pf hv = ov + t * dv;
  const float4 b = tri->b, c = tri->c;
  const zk_pf beta = hu * b.x + hv * b.y + b.z;
  const zk_pf gamma = hu * c.x + hv * c.y + c.z;
  m &= (beta >= 0.0f) & (gamma >= 0.0f) & ~(beta + gamma > 1.0f);
  m &= (t < hit->t) | ((zk_pu)(as_uint(b.w)) < hit->id);
  hit->t = select(hit->t, t, m);
  hit->u = select(hit->u, beta, m);
  hit->v = select(hit->v, gamma, m);
  hit->id = select(hit->id, (zk_pu)(as_uint(b.w)), m);
  return m;
}

/* The sphere test (zk_intersect_sphere) for the lanes in `active`; updates those it hits closer. */
inline zk_pi zk_intersect_sphere_packet(__global const DevPrimitive* s, const ZkPacket* p, zk_pi active,
                                        ZkPacketHit* hit) {
  const float4 n = s->n, b4 = s->b;
  const zk_pf ocx = p->ox - n.x, ocy = p->oy - n.y, ocz = p->oz - n.z;
  const float r2 = b4.y;
  const zk_pf a = p->dx * p->dx + p->dy * p->dy + p->dz * p->dz;
  const zk_pf b = ocx * p->dx + ocy * p->dy + ocz * p->dz;
  const zk_pf f = b / a;
  const zk_pf lx = ocx - f * p->dx, ly = ocy - f * p->dy, lz = ocz - f * p->dz;
  const zk_pf disc = r2 - (lx * lx + ly * ly + lz * lz);
  zk_pi m = active & (disc >= 0.0f);
  if (!any(m)) return m;
  const zk_pf c = (ocx * ocx + ocy * ocy + ocz * ocz) - r2;
  const zk_pf q = -b - copysign(sqrt(a * disc), b);
  const zk_pf t0 = c / q, t1 = q / a;
  const zk_pf near = fmin(t0, t1), far = fmax(t0, t1);
  const zk_pi near_ok = (near >= p->tmin) & (near <= hit->t);
  const zk_pi far_ok = (far >= p->tmin) & (far <= hit->t);
  const zk_pf t = select(far, near, near_ok);
  m &= near_ok | far_ok;
  m &= (t < hit->t) | ((zk_pu)(as_uint(b4.w)) < hit->id);
  hit->t = select(hit->t, t, m);
  hit->u = select(hit->u, (zk_pf)(0.0f), m);
  hit->v = select(hit->v, (zk_pf)(0.0f), m);
  hit->id = select(hit->id, (zk_pu)(as_uint(b4.w)), m);
  return m;
}

/* Lanes of a packet still tracing, in `m` (a lane is -1 or 0). Lane by lane, not by halving
 * the vector (m.lo + m.hi, …): Oclgrind 21.10's uninitialised-value check loses track of the
 * lanes of the narrow .lo/.hi vectors and reports every branch on the count (a false report;
 * PoCL compiles both forms into the same few instructions). */
inline int zk_count_lanes(zk_pi m) {
  const int s = m.s0 + m.s1 + m.s2 + m.s3 + m.s4 + m.s5 + m.s6 + m.s7
#if ZK_PACKET_WIDTH == 16
                + m.s8 + m.s9 + m.sa + m.sb + m.sc + m.sd + m.se + m.sf
#endif
      ;
  return -s;
}

/* What a packet did, summed per work item (intersect_*.cl write them out when asked):
 * node visits of the packet, the active lanes at them, and lanes finished alone. */
typedef struct ZkLaneStats {
  uint visits, lanes, alone;
} ZkLaneStats;

/* lane_stats[0..3] += packets, visits, active lanes at them, lanes finished alone (zrak bench);
 * 64-bit atomic adds or their 32-bit pairs (lib/accumulate.cl). */
inline void zk_add_lane_stats(uint collect, __global ulong* lane_stats, const ZkLaneStats* s) {
  if (!collect) return;
  __global long* c = (__global long*)lane_stats;
  zk_atomic_add_64(&c[0], 1);
  zk_atomic_add_64(&c[1], (long)s->visits);
  zk_atomic_add_64(&c[2], (long)s->lanes);
  zk_atomic_add_64(&c[3], (long)s->alone);
}

/* Below this many active lanes a packet's node is cheaper walked by each lane alone: a step
 * of 16 lanes costs several one-ray steps (two AVX2 registers per vector, the masks, the
 * reductions), so a packet whose rays have parted pays for lanes that do nothing. Each lane
 * walks the node's subtree over its own interval (zk_kd_walk), which is what it would have
 * met inside the packet, so hits stay the same bit for bit (tested). 0 turns it off. */
#ifndef ZK_PACKET_ALONE_LANES
#define ZK_PACKET_ALONE_LANES 3
#endif

inline ZkPacketHit zk_kd_traverse_packet(__global const DevKdNode* nodes, __global const DevPrimitive* leaf_prims,
                                         DevKdInfo info, const ZkPacket* p, int any_hit, ZkLaneStats* stats) {
  ZkPacketHit hit;
  hit.t = p->tmax;
  hit.u = hit.v = (zk_pf)(0.0f);
  hit.id = (zk_pu)(ZK_MISS);
  const zk_pi lanes = p->tmin <= p->tmax; /* rays that exist and have an interval at all */
  if (info.bounds_min.x > info.bounds_max.x) return hit;

  const zk_pf idx = 1.0f / p->dx, idy = 1.0f / p->dy, idz = 1.0f / p->dz;
  zk_pf tmin = p->tmin, tmax = p->tmax;
  zk_clip_slab_packet((info.bounds_min.x - p->ox) * idx, (info.bounds_max.x - p->ox) * idx, &tmin, &tmax);
  zk_clip_slab_packet((info.bounds_min.y - p->oy) * idy, (info.bounds_max.y - p->oy) * idy, &tmin, &tmax);
  zk_clip_slab_packet((info.bounds_min.z - p->oz) * idz, (info.bounds_max.z - p->oz) * idz, &tmin, &tmax);

#if ZK_PACKET_ALONE_LANES > 0
  /* Each lane's ray, for walking it alone. */
  float ray_ox[ZK_PACKET_WIDTH], ray_oy[ZK_PACKET_WIDTH], ray_oz[ZK_PACKET_WIDTH], ray_dx[ZK_PACKET_WIDTH],
      ray_dy[ZK_PACKET_WIDTH], ray_dz[ZK_PACKET_WIDTH], ray_tmin[ZK_PACKET_WIDTH];
  zk_pstore(p->ox, 0, ray_ox), zk_pstore(p->oy, 0, ray_oy), zk_pstore(p->oz, 0, ray_oz);
  zk_pstore(p->dx, 0, ray_dx), zk_pstore(p->dy, 0, ray_dy), zk_pstore(p->dz, 0, ray_dz);
  zk_pstore(p->tmin, 0, ray_tmin);
#endif
  uint stack_node[ZK_KD_STACK];
  zk_pf stack_tmin[ZK_KD_STACK], stack_tmax[ZK_KD_STACK];
  int top = 0;
  uint index = 0;
  zk_pi done = ~lanes; /* any hit: lanes that found an occluder (or have no ray) */
  /* Bit a of same_sign: all rays' directions along axis a are non-zero and of one sign,
   * that of bit a of positive_sign. */
  uint same_sign = 0u, positive_sign = 0u;
  const zk_pf dirs[3] = {p->dx, p->dy, p->dz};
  for (uint a = 0; a < 3; ++a) {
    if (all((dirs[a] > 0.0f) | ~lanes)) same_sign |= 1u << a, positive_sign |= 1u << a;
    else if (all((dirs[a] < 0.0f) | ~lanes)) same_sign |= 1u << a;
  }
  for (;;) {
    /* Lanes that still need this node: a non-empty interval that starts before their
     * closest hit (and, for any hit, no occluder yet). */
    const zk_pi active = (tmin <= tmax) & (tmin <= hit.t) & ~done;
    if (any(active)) {
      const int lanes_active = zk_count_lanes(active);
      stats->visits += 1u;
      stats->lanes += (uint)lanes_active;
#if ZK_PACKET_ALONE_LANES > 0
      if (lanes_active <= ZK_PACKET_ALONE_LANES) {
        stats->alone += (uint)lanes_active;
        float lo[ZK_PACKET_WIDTH], hi[ZK_PACKET_WIDTH], ht[ZK_PACKET_WIDTH], hu[ZK_PACKET_WIDTH], hv[ZK_PACKET_WIDTH];
        uint hid[ZK_PACKET_WIDTH];
        int act[ZK_PACKET_WIDTH];
        zk_pstore(tmin, 0, lo), zk_pstore(tmax, 0, hi), zk_pstore(active, 0, act);
        zk_pstore(hit.t, 0, ht), zk_pstore(hit.u, 0, hu), zk_pstore(hit.v, 0, hv), zk_pstore(hit.id, 0, hid);
        for (uint l = 0; l < ZK_PACKET_WIDTH; ++l) {
          if (!act[l]) continue;
          DevHit h;
          h.t = ht[l], h.id = hid[l], h.u = hu[l], h.v = hv[l];
          const float3 org = (float3)(ray_ox[l], ray_oy[l], ray_oz[l]), dir = (float3)(ray_dx[l], ray_dy[l], ray_dz[l]);
          zk_kd_walk(nodes, leaf_prims, index, lo[l], hi[l], org, dir, (float3)(1.0f) / dir, ray_tmin[l], &h, any_hit);
          ht[l] = h.t, hid[l] = h.id, hu[l] = h.u, hv[l] = h.v;
        }
        hit.t = zk_pload(0, ht), hit.u = zk_pload(0, hu), hit.v = zk_pload(0, hv), hit.id = zk_pload(0, hid);
        if (any_hit) {
          done |= hit.id != (zk_pu)(ZK_MISS);
          if (all(done)) return hit;
        }
      } else
#endif
      {
      const DevKdNode node = nodes[index];
      if (!zk_node_is_leaf(node)) {
        const uint axis = zk_node_axis(node);
        const float split = zk_node_split(node);
        const zk_pf o = zk_pick(axis, p->ox, p->oy, p->oz);
        const zk_pf t_plane = (split - o) * zk_pick(axis, idx, idy, idz);
        const uint below = index + 1u, above = zk_node_above_child(node);
        if (same_sign & (1u << axis)) {
          /* Every ray runs the same way along this axis (Wald's case): the near child is the
           * one the rays come from, for all of them; per lane, near gets [tmin, t_plane] and
           * far [t_plane, tmax], either empty when the ray stays on one side. This is the
           * one-ray rule of zk_kd_traverse, whose NaN case needs a zero direction. */
          const int positive = (positive_sign >> axis) & 1u;
          const uint near = positive ? below : above, far = positive ? above : below;
          const zk_pf near_tmax = fmin(tmax, t_plane), far_tmin = fmax(tmin, t_plane);
          const int need_near = any(active & (tmin <= near_tmax));
          const int need_far = any(active & (far_tmin <= tmax));
          if (need_near && need_far) {
            stack_node[top] = far;
            stack_tmin[top] = far_tmin;
            stack_tmax[top] = tmax;
            ++top;
            index = near;
            tmax = near_tmax;
          } else {
            index = need_near ? near : far;  /* the intervals stay as they are */
          }
          continue;
        }
        /* Rays running both ways (or along the plane): each lane picks its own first child. */
        const zk_pf d = zk_pick(axis, p->dx, p->dy, p->dz);
        const zk_pi below_first = (o < split) | ((o == split) & (d > 0.0f));
        /* The one-ray cases of zk_kd_traverse, per lane. */
        const zk_pi in_plane = isnan(t_plane);
        const zk_pi only_first = ~in_plane & ((t_plane > tmax) | (t_plane < 0.0f));
        const zk_pi only_second = ~in_plane & ~only_first & (t_plane < tmin);
        const zk_pi both = ~in_plane & ~only_first & ~only_second;
        const zk_pi first_ok = active & ~only_second, second_ok = active & ~only_first;
        const zk_pf first_tmax = select(tmax, t_plane, both), second_tmin = select(tmin, t_plane, both);
        /* The same per child: below / above. Lanes that skip a child get an empty interval. */
        const zk_pi below_ok = select(second_ok, first_ok, below_first);
        const zk_pi above_ok = select(first_ok, second_ok, below_first);
        const zk_pf below_tmin = select((zk_pf)(INFINITY), select(second_tmin, tmin, below_first), below_ok);
        const zk_pf below_tmax = select((zk_pf)(-INFINITY), select(tmax, first_tmax, below_first), below_ok);
        const zk_pf above_tmin = select((zk_pf)(INFINITY), select(tmin, second_tmin, below_first), above_ok);
        const zk_pf above_tmax = select((zk_pf)(-INFINITY), select(first_tmax, tmax, below_first), above_ok);
        /* Below first when any active lane meets it first (coherent rays all agree). */
        const int go_below = any(active & below_first) || !any(active & ~below_first);
        const uint near = go_below ? below : above, far = go_below ? above : below;
        const zk_pi near_ok = go_below ? below_ok : above_ok, far_ok = go_below ? above_ok : below_ok;
        if (any(far_ok)) {
          stack_node[top] = far;
          stack_tmin[top] = go_below ? above_tmin : below_tmin;
          stack_tmax[top] = go_below ? above_tmax : below_tmax;
          ++top;
        }
        if (any(near_ok)) {
          index = near;
          tmin = go_below ? below_tmin : above_tmin;
          tmax = go_below ? below_tmax : above_tmax;
          continue;
        }
      } else {
        const uint count = zk_node_prim_count(node), offset = zk_node_prim_offset(node);
        for (uint i = 0; i < count; ++i) {
          __global const DevPrimitive* prim = leaf_prims + offset + i;
          /* Only the lanes whose own interval reaches this leaf: each lane tests exactly
           * the leaves its one-ray traversal would, whatever its packet. */
          const zk_pi m = as_uint(prim->n.w) == ZK_PRIM_SPHERE ? zk_intersect_sphere_packet(prim, p, active, &hit)
                                                               : zk_intersect_triangle_packet(prim, p, active, &hit);
          if (any_hit) {
            done |= m;
            if (all(done)) return hit;
          }
        }
      }
      }
    }
    if (top == 0) break;
    --top;
    index = stack_node[top];
    tmin = stack_tmin[top];
    tmax = stack_tmax[top];
  }
  return hit;
}

#endif /* ZK_PACKET_WIDTH > 1 */
