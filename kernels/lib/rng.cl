/* Counter-based random numbers (docs/architecture.md, "Determinism"): a number is a hash of
 * (frame seed, pixel, sample, ray-tree address, purpose), so it is the same whatever order rays
 * run in. The host's copy for tests is in tests/support/render_reference.h. */
inline uint zk_pcg(uint v) {
  const uint state = v * 747796405u + 2891336453u;
  const uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

/* Uniform in [0, 1), 24 bits. */
inline float zk_random(uint seed, uint pixel, uint sample, uint address, uint purpose) {
  const uint h = zk_pcg(seed ^ zk_pcg(pixel ^ zk_pcg(sample ^ zk_pcg(address ^ zk_pcg(purpose)))));
  return (float)(h >> 8) * (1.0f / 16777216.0f);
}

/* Purposes: what a random number is for, so that no two uses share one. */
#define ZK_RNG_JITTER_X 0u
#define ZK_RNG_JITTER_Y 1u
#define ZK_RNG_LIGHT 16u /* + 2 · (light · 4096 + sample) for u, + 1 for v */
#define ZK_RNG_GLOSSY 0x40000000u /* + 2 · ray for u, + 1 for v */

/* The address of a child in the ray tree: reflection 1, refraction 2, glossy ray g: 3 + g. */
inline uint zk_child_address(uint address, uint branch) { return zk_pcg(address * 31u + branch); }
