/* Material parameters at a hit (docs/architecture.md, "Shading model"):
 * constant × texture(R(rotation) · (uv · scale) + offset), R = [c s; -s c], operation for
 * operation the host reference host/scene/material.cpp. `lod`: the hit's ray-cone level of
 * detail before the texture's size (zk_cone_lod; -INFINITY: level 0), which each texture turns
 * into its own (zk_texture_lod; a rotation keeps areas, so it does not enter). */
inline float3 zk_material_sample(DevMaterialParam p, __global const DevTexture* textures,
                                 __global const float* texels, float2 uv, float lod) {
  float2 st = (float2)(uv.x * p.uv.x + p.uv.z, uv.y * p.uv.y + p.uv.w);
  if (p.rotation != 0.0f) {
    const float c = p.rotation_cos, s = p.rotation_sin;
    const float su = uv.x * p.uv.x, sv = uv.y * p.uv.y;
    st = (float2)(c * su + s * sv + p.uv.z, c * sv - s * su + p.uv.w);
  }
  const DevTexture t = textures[p.texture];
  return zk_sample_trilinear(texels, t, st, zk_texture_lod(t, p.uv.xy, lod));
}

inline float3 zk_material_rgb(DevMaterialParam p, __global const DevTexture* textures,
                              __global const float* texels, float2 uv, float lod) {
  if (p.texture == ZK_NO_TEXTURE) return p.value.xyz;
  return p.value.xyz * zk_material_sample(p, textures, texels, uv, lod);
}

/* A greyscale texture samples as (g, g, g): the mean is g itself. */
inline float zk_material_scalar(DevMaterialParam p, __global const DevTexture* textures,
                                __global const float* texels, float2 uv, float lod) {
  if (p.texture == ZK_NO_TEXTURE) return p.value.x;
  const float3 t = zk_material_sample(p, textures, texels, uv, lod);
  return p.value.x * ((t.x + t.y + t.z) / 3.0f);
}
