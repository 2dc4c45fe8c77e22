/* evaluate_materials — every parameter of a material at a (u, v), for the [cl] test that
 * checks kernels/lib/material.cl against the host reference.
 * Reads:  queries[count] (material index in .x as uint bits, u in .y, v in .z, the cone's level
 *         of detail in .w), materials,
 *         textures, texels.
 * Writes: out[3 * i] = (color.xyz, kd), out[3 * i + 1] = (ks, shininess, kr, gloss),
 *         out[3 * i + 2] = (kt, ior, 0, 0), out[3 * count + i] = (absorption.xyz, 0). */
__kernel void evaluate_materials(__global const float4* queries, __global float4* out, uint count,
                                 __global const DevMaterial* materials, __global const DevTexture* textures,
                                 __global const float* texels) {
  const uint i = get_global_id(0);
  if (i >= count) return;
  const float4 q = queries[i];
  const DevMaterial m = materials[as_uint(q.x)];
  const float2 uv = (float2)(q.y, q.z);
  const float lod = q.w;
  out[3 * i] = (float4)(zk_material_rgb(m.color, textures, texels, uv, lod), zk_material_scalar(m.kd, textures, texels, uv, lod));
  out[3 * i + 1] = (float4)(zk_material_scalar(m.ks, textures, texels, uv, lod), zk_material_scalar(m.shininess, textures, texels, uv, lod),
                            zk_material_scalar(m.kr, textures, texels, uv, lod), zk_material_scalar(m.gloss, textures, texels, uv, lod));
  out[3 * i + 2] = (float4)(zk_material_scalar(m.kt, textures, texels, uv, lod), zk_material_scalar(m.ior, textures, texels, uv, lod),
                            0.0f, 0.0f);
  out[3 * count + i] = (float4)(zk_material_rgb(m.absorption, textures, texels, uv, lod), 0.0f);
}
