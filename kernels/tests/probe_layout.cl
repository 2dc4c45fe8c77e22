/* probe_layout — what this device's compiler made of every struct in the shared header.
 * Writes: out[i], in ZK_LAYOUT order: sizeof and alignment of each struct, offset of each
 * field. A [cl] test compares them with the host's (host/device/layout_check.cpp). */
#define ZK_ALIGN_PROBE(T) struct zk_align_probe_##T { char c; T t; };
#define ZK_PROBE_DECL_S(T, size, align) ZK_ALIGN_PROBE(T)
#define ZK_PROBE_DECL_F(T, field, offset)
ZK_LAYOUT(ZK_PROBE_DECL_S, ZK_PROBE_DECL_F)

#define ZK_PROBE_S(T, size, align)                                  \
  out[i++] = (uint)sizeof(T);                                       \
  out[i++] = (uint)__builtin_offsetof(struct zk_align_probe_##T, t);
#define ZK_PROBE_F(T, field, offset) out[i++] = (uint)__builtin_offsetof(T, field);

__kernel void probe_layout(__global uint* out) {
  if (get_global_id(0) != 0) return;
  uint i = 0;
  ZK_LAYOUT(ZK_PROBE_S, ZK_PROBE_F)
}
