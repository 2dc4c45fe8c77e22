/* probe_layout — what this device's compiler made of every struct in the shared header.
 * Writes: out[i < capacity], in ZK_LAYOUT order: sizeof and alignment of each struct, offset
 * of each field; out[capacity]: the count. A [cl] test compares them with the host's
 * (host/device/layout_check.cpp). */
#define ZK_ALIGN_PROBE(T) struct zk_align_probe_##T { char c; T t; };
#define ZK_PROBE_DECL_S(T, size, align) ZK_ALIGN_PROBE(T)
#define ZK_PROBE_DECL_F(T, field, offset)
ZK_LAYOUT(ZK_PROBE_DECL_S, ZK_PROBE_DECL_F)

/* `capacity` bounds the writes: a host built from another version of the header has a
 * shorter table, and its test must fail, not overrun the buffer. `out[capacity]` gets the
 * number of entries the device has. */
#define ZK_PROBE_PUT(value) \
  if (i < capacity) out[i] = (uint)(value); \
  ++i;
#define ZK_PROBE_S(T, size, align) \
  ZK_PROBE_PUT(sizeof(T))          \
  ZK_PROBE_PUT(__builtin_offsetof(struct zk_align_probe_##T, t))
#define ZK_PROBE_F(T, field, offset) ZK_PROBE_PUT(__builtin_offsetof(T, field))

__kernel void probe_layout(__global uint* out, uint capacity) {
  if (get_global_id(0) != 0) return;
  uint i = 0;
  ZK_LAYOUT(ZK_PROBE_S, ZK_PROBE_F)
  out[capacity] = i;
}
