/* reorder_rays — coherent packets out of an incoherent queue (docs/architecture.md,
 * "Packets and the GPU path"): a stable counting sort of the rays by their direction's
 * octant and a coarse Morton cell of their origin (zrak_shared.h, ZK_RAY_SORT_CELL_BITS),
 * before intersect_closest/intersect_any trace them in that order.
 *   ray_keys:      per block of ZK_RAY_SORT_BLOCK rays: each ray's key, the block's count
 *                  of each key (counts[key * blocks + block])
 *   key_offsets:   counts → exclusive prefix sums in (key, block) order, in place (one item)
 *   scatter_order: per block, in ray order: order[offset[key]++] = i
 * Rays of one octant all run the same way along every axis, so a packet of them takes the
 * one-direction path at every split (kdtree_traverse_packet.cl). Stable: inside a key the
 * queue's own order stays (rays of neighbouring pixels), and no atomics decide anything, so
 * the order is the same every run. Hits do not depend on it at all (tested), only speed.
 * Work: one work item per block (key_offsets: one). */

#if ZK_RAY_SORT_CELL_BITS > 4
#error "ZK_RAY_SORT_CELL_BITS: keys are 16 bits"
#endif

/* The key: the octant (bits: x, y, z direction negative) above the origin's Morton cell on
 * a 2^bits grid per axis over the scene's bounds lo … lo + 1 / inv_extent. */
inline uint zk_ray_key(DevRay r, float4 lo, float4 inv_extent) {
  const float3 d = r.dir_tmax.xyz;
  const uint octant = (d.x < 0.0f ? 4u : 0u) | (d.y < 0.0f ? 2u : 0u) | (d.z < 0.0f ? 1u : 0u);
#if ZK_RAY_SORT_CELL_BITS > 0
  const float top = (float)((1 << ZK_RAY_SORT_CELL_BITS) - 1);
  const float3 g = (r.org_tmin.xyz - lo.xyz) * inv_extent.xyz * (float)(1 << ZK_RAY_SORT_CELL_BITS);
  const uint x = (uint)clamp(g.x, 0.0f, top), y = (uint)clamp(g.y, 0.0f, top), z = (uint)clamp(g.z, 0.0f, top);
  uint m = 0u;
  for (uint b = 0; b < ZK_RAY_SORT_CELL_BITS; ++b)
    m |= (((x >> b) & 1u) << (3u * b + 2u)) | (((y >> b) & 1u) << (3u * b + 1u)) | (((z >> b) & 1u) << (3u * b));
  return (octant << (3 * ZK_RAY_SORT_CELL_BITS)) | m;
#else
  return octant;
#endif
}

__kernel void ray_keys(__global const DevRay* rays, uint count, float4 lo, float4 inv_extent, __global ushort* keys,
                       __global uint* counts, uint blocks) {
  const uint block = get_global_id(0);
  if (block >= blocks) return;
  uint c[ZK_RAY_SORT_BINS];
  for (uint k = 0; k < ZK_RAY_SORT_BINS; ++k) c[k] = 0u;
  const uint end = min(count, (block + 1u) * ZK_RAY_SORT_BLOCK);
  for (uint i = block * ZK_RAY_SORT_BLOCK; i < end; ++i) {
    const uint key = zk_ray_key(rays[i], lo, inv_extent);
    keys[i] = (ushort)key;
    ++c[key];
  }
  for (uint k = 0; k < ZK_RAY_SORT_BINS; ++k) counts[k * blocks + block] = c[k];
}

__kernel void key_offsets(__global uint* counts, uint blocks) {
  if (get_global_id(0) != 0) return;
  const uint entries = blocks * ZK_RAY_SORT_BINS;
  uint sum = 0u;
  for (uint e = 0; e < entries; ++e) {
    const uint c = counts[e];
    counts[e] = sum;
    sum += c;
  }
}

__kernel void scatter_order(__global const ushort* keys, uint count, __global const uint* offsets, uint blocks,
                            __global uint* order) {
  const uint block = get_global_id(0);
  if (block >= blocks) return;
  uint next[ZK_RAY_SORT_BINS];
  for (uint k = 0; k < ZK_RAY_SORT_BINS; ++k) next[k] = offsets[k * blocks + block];
  const uint end = min(count, (block + 1u) * ZK_RAY_SORT_BLOCK);
  for (uint i = block * ZK_RAY_SORT_BLOCK; i < end; ++i) order[next[keys[i]]++] = i;
}
