/* Bilinear texture sampling with wrap modes, operation for operation the host reference
 * host/scene/texture.cpp (sample_bilinear): texel centres at (i + 0.5) / width, v = 0 at the
 * bottom row, the four neighbours each wrapped on their own. */

/* The coordinate brought into a small range first (no integer overflow for huge values);
 * NaN or inf samples as 0. */
inline float zk_reduce_coordinate(float t, uint wrap) {
  if (!isfinite(t)) return 0.0f;
  if (wrap == ZK_WRAP_REPEAT) return t - floor(t);
  if (wrap == ZK_WRAP_MIRROR) return t - 2.0f * floor(0.5f * t); /* period 2 */
  return clamp(t, -1.0f, 2.0f);
}

inline int zk_wrap_index(int i, int n, uint wrap) {
  if (wrap == ZK_WRAP_REPEAT) return ((i % n) + n) % n;
  if (wrap == ZK_WRAP_CLAMP) return clamp(i, 0, n - 1);
  const int m = ((i % (2 * n)) + 2 * n) % (2 * n);
  return m < n ? m : 2 * n - 1 - m;
}

inline float3 zk_texel(__global const float* texels, DevTexture t, int x, int row) {
  const uint i = t.offset + ((uint)row * t.width + (uint)x) * t.channels;
  return t.channels == 1u ? (float3)(texels[i]) : (float3)(texels[i], texels[i + 1], texels[i + 2]);
}

inline float3 zk_sample_bilinear(__global const float* texels, DevTexture t, float2 uv) {
  const int w = (int)t.width, h = (int)t.height;
  const float x = zk_reduce_coordinate(uv.x, t.wrap) * (float)w - 0.5f;
  const float y = zk_reduce_coordinate(uv.y, t.wrap) * (float)h - 0.5f;
  const float x0f = floor(x), y0f = floor(y);
  const float fx = x - x0f, fy = y - y0f;
  const int x0 = (int)x0f, y0 = (int)y0f;
  const int xa = zk_wrap_index(x0, w, t.wrap), xb = zk_wrap_index(x0 + 1, w, t.wrap);
  const int ra = h - 1 - zk_wrap_index(y0, h, t.wrap), rb = h - 1 - zk_wrap_index(y0 + 1, h, t.wrap);
  const float3 bottom = (1.0f - fx) * zk_texel(texels, t, xa, ra) + fx * zk_texel(texels, t, xb, ra);
  const float3 top = (1.0f - fx) * zk_texel(texels, t, xa, rb) + fx * zk_texel(texels, t, xb, rb);
  return (1.0f - fy) * bottom + fy * top;
}
