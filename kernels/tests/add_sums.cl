/* add_sums — sums[targets[i]] += values[i] for every i at once, through zk_atomic_add_64 (the
 * pixel sums' addition, lib/accumulate.cl), for the [cl] test that checks both of its paths
 * (64-bit atomics, 32-bit pairs) against the host's integer sums under contention and across
 * the 32-bit carry. */
__kernel void add_sums(uint count, __global const long* values, __global const uint* targets, __global long* sums) {
  const uint i = get_global_id(0);
  if (i < count) zk_atomic_add_64(&sums[targets[i]], values[i]);
}
