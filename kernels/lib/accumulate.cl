/* Adding to a pixel's sum: fixed point (ZK_FIXED_ONE per unit) with 64-bit integer atomics,
 * so that the sum does not depend on the order rays ran in
 * (docs/architecture.md, "Determinism"). */
#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable

inline void zk_add_to_pixel(__global long* sums, uint pixel, float3 c) {
  atom_add(&sums[3 * pixel + 0], convert_long_rte(c.x * ZK_FIXED_ONE));
  atom_add(&sums[3 * pixel + 1], convert_long_rte(c.y * ZK_FIXED_ONE));
  atom_add(&sums[3 * pixel + 2], convert_long_rte(c.z * ZK_FIXED_ONE));
}
