/* Texture sampling with wrap modes and mip-maps, operation for operation the host reference
 * host/scene/texture.cpp (sample_bilinear, sample_trilinear, cone_lod, texture_lod): texel
 * centres at (i + 0.5) / width, v = 0 at the bottom row, the four neighbours each wrapped on
 * their own; a texture's mip levels follow level 0 in the texel buffer (docs/architecture.md,
 * "Texture level of detail"). */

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

/* Bilinear in the level `t` describes (offset, width, height: level 0 as flattened). */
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

/* The next mip level after the one `t` describes: it follows in the buffer, both sizes halved
 * (rounding down, never below 1). */
inline DevTexture zk_next_level(DevTexture t) {
  t.offset += t.width * t.height * t.channels;
  t.width = max(1u, t.width / 2u);
  t.height = max(1u, t.height / 2u);
  return t;
}

/* Trilinear at level of detail `lod` (host: sample_trilinear): lod <= 0 or NaN is level 0's
 * bilinear itself; at or past the last level, the last level; else levels floor(lod) and the
 * next blended by the fraction. */
inline float3 zk_sample_trilinear(__global const float* texels, DevTexture t, float2 uv, float lod) {
  if (!(lod > 0.0f) || t.levels <= 1u) return zk_sample_bilinear(texels, t, uv);
  const float last = (float)(t.levels - 1u);
  const float k = lod >= last ? last : floor(lod);
  const uint level = (uint)k;
  for (uint i = 0u; i < level; ++i) t = zk_next_level(t);
  const float3 a = zk_sample_bilinear(texels, t, uv);
  if (lod >= last) return a;
  const float f = lod - k;
  const float3 b = zk_sample_bilinear(texels, zk_next_level(t), uv);
  return (1.0f - f) * a + f * b;
}

/* A ray cone's level of detail at a triangle hit before the texture's size (host: cone_lod):
 * 0.5 log2(uv area / world area) + log2(|width| / |cos|), both areas twice the triangle's. */
inline float zk_cone_lod(float2 uv0, float2 uv1, float2 uv2, float world_area, float cone_width, float cos_nd) {
  const float e1u = uv1.x - uv0.x, e1v = uv1.y - uv0.y, e2u = uv2.x - uv0.x, e2v = uv2.y - uv0.y;
  const float uv_area = fabs(e1u * e2v - e2u * e1v);
  return 0.5f * log2(uv_area / world_area) + log2(fabs(cone_width) / fabs(cos_nd));
}

/* The level of detail in texture t, whose coordinates are scaled by `scale` (host: texture_lod). */
inline float zk_texture_lod(DevTexture t, float2 scale, float lod) {
  return lod + 0.5f * log2((float)t.width * (float)t.height * fabs(scale.x * scale.y));
}
