/* Adding to a pixel's sum: fixed point (ZK_FIXED_ONE per unit) with 64-bit integer atomics,
 * so that the sum does not depend on the order rays ran in
 * (docs/architecture.md, "Determinism").
 *
 * 64-bit atomics (cl_khr_int64_base_atomics) are optional in OpenCL 1.2. The host sets
 * ZK_INT64_ATOMICS to 1 where the device has them (host/cl/program.cpp) and to 0 elsewhere or
 * when ZRAK_NO_INT64_ATOMICS=1 asks for the other path, which adds the two 32-bit halves with
 * the 32-bit atomics every OpenCL 1.1+ device has: the low half first, then the high half plus
 * the carry that this very addition made out of the low one (the old value atomic_add returns
 * says whether it wrapped). Each addition's carry is exactly its own, so once every addition
 * of a kernel is done the two words hold the 64-bit sum, bit for bit — only a reader in the
 * same kernel could see a half-done sum, and none reads them there (accumulate and
 * shade_surface only add; resolve runs after). */
#ifndef ZK_INT64_ATOMICS
#define ZK_INT64_ATOMICS 1
#endif

#if ZK_INT64_ATOMICS
#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable
inline void zk_atomic_add_64(__global long* p, long v) { atom_add(p, v); }
#else
inline void zk_atomic_add_64(__global long* p, long v) {
#ifdef __ENDIAN_LITTLE__
  __global uint* low_word = (__global uint*)p;
  __global uint* high_word = low_word + 1;
#else
  __global uint* high_word = (__global uint*)p;
  __global uint* low_word = high_word + 1;
#endif
  const ulong u = as_ulong(v);
  const uint lo = (uint)u, hi = (uint)(u >> 32);
  const uint old = atomic_add(low_word, lo);
  const uint carry = old + lo < old ? 1u : 0u; /* the low word wrapped: this addition's carry */
  if (hi + carry != 0u) atomic_add(high_word, hi + carry);
}
#endif

inline void zk_add_to_pixel(__global long* sums, uint pixel, float3 c) {
  zk_atomic_add_64(&sums[3 * pixel + 0], convert_long_rte(c.x * ZK_FIXED_ONE));
  zk_atomic_add_64(&sums[3 * pixel + 1], convert_long_rte(c.y * ZK_FIXED_ONE));
  zk_atomic_add_64(&sums[3 * pixel + 2], convert_long_rte(c.z * ZK_FIXED_ONE));
}
