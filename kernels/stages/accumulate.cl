/* accumulate — what the unblocked shadow rays bring to their pixels.
 * Reads:  shadow_info[count] (contribution, pixel), occluded[count] (from intersect_any).
 * Writes: pixel sums (fixed-point atomics: the same sums in any order).
 * Next stage: the next depth's intersect_closest, or resolve. */
__kernel void accumulate(uint count, __global const DevShadowInfo* shadow_info, __global const uint* occluded,
                         __global long* sums) {
  const uint i = get_global_id(0);
  if (i >= count || occluded[i] != 0u) return;
  const float4 c = shadow_info[i].contribution;
  zk_add_to_pixel(sums, as_uint(c.w), c.xyz);
}

/* clear_sums — zeroes n longs (a frame's pixel sums) before its first batch. A kernel, not
 * clEnqueueFillBuffer: the same on every device, and Oclgrind 21.10's uninitialised-value
 * check does not count a fill as writing the buffer (it then reported every pixel resolve
 * wrote). */
__kernel void clear_sums(uint n, __global long* sums) {
  const uint i = get_global_id(0);
  if (i < n) sums[i] = 0;
}
