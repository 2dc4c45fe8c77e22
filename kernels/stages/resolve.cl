/* resolve — pixel sums to the image: the mean of each pixel's samples, linear float RGB.
 * Reads:  sums[3 · pixels] (fixed point) of the frame's samples, or under progressive
 *         refinement those of every frame accumulated so far; `scale` = 1 / (ZK_FIXED_ONE ×
 *         those samples), computed on the host (resolve_scale in host/render/renderer.cpp,
 *         whose resolve_sums does this kernel's arithmetic bit for bit: `zrak merge`).
 * Writes: image[pixels] (RGB, w = 1).
 * Next stage: none (the host writes the file or shows it). */
__kernel void resolve(uint pixels, float scale, __global const long* sums, __global float4* image) {
  const uint i = get_global_id(0);
  if (i >= pixels) return;
  image[i] = (float4)((float)sums[3 * i] * scale, (float)sums[3 * i + 1] * scale, (float)sums[3 * i + 2] * scale, 1.0f);
}
