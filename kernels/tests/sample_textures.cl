/* sample_textures — zk_sample_trilinear for a list of queries, for the [cl] tests that check it
 * against the host reference.
 * Reads:  queries[count] (texture index in .x as uint bits, u in .y, v in .z, level of detail
 *         in .w: 0 or less is bilinear in level 0), textures, texels.
 * Writes: out[count]: the sampled RGB in .xyz. */
__kernel void sample_textures(__global const float4* queries, __global float4* out, uint count,
                              __global const DevTexture* textures, __global const float* texels) {
  const uint i = get_global_id(0);
  if (i >= count) return;
  const float4 q = queries[i];
  const float3 c = zk_sample_trilinear(texels, textures[as_uint(q.x)], (float2)(q.y, q.z), q.w);
  out[i] = (float4)(c, 0.0f);
}
