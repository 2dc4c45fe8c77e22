/* generate_camera_rays — one ray per (pixel, sample) of a batch.
 * Reads:  pixel_order[first_pixel …] (pixel indices in tile order), the frame's camera.
 * Writes: rays[count], paths[count] (weight 1, depth 0; a ray cone of width 0 and the
 *         frame's pixel spread angle). Ray i is sample first_sample + i % spp
 *         of pixel pixel_order[first_pixel + i / spp]; without jitter it passes through the
 *         pixel's centre, with it sample k lands where (seed, pixel, k) say, so frames of
 *         samples k … k + n - 1 add up to one frame of them all (anti-aliasing).
 * Next stage: intersect_closest. */
__kernel void generate_camera_rays(__global const uint* pixel_order, uint first_pixel, uint count, DevFrame frame,
                                   __global DevRay* rays, __global DevPathState* paths) {
  const uint i = get_global_id(0);
  if (i >= count) return;
  const uint pixel = pixel_order[first_pixel + i / frame.spp];
  const uint sample = frame.first_sample + i % frame.spp;
  const uint x = pixel % frame.width, y = pixel / frame.width;
  float jx = 0.5f, jy = 0.5f;
  if (frame.jitter) {
    jx = zk_random(frame.seed, pixel, sample, 1u, ZK_RNG_JITTER_X);
    jy = zk_random(frame.seed, pixel, sample, 1u, ZK_RNG_JITTER_Y);
  }
  const float sx = 2.0f * ((float)x + jx) / (float)frame.width - 1.0f;
  const float sy = 1.0f - 2.0f * ((float)y + jy) / (float)frame.height;
  const float3 d = normalize(frame.forward.xyz + sx * frame.right.xyz + sy * frame.up.xyz);
  DevRay r;
  r.org_tmin = (float4)(frame.eye.xyz, 0.0f);
  r.dir_tmax = (float4)(d, INFINITY);
  rays[i] = r;
  DevPathState s;
  s.weight = (float4)(1.0f, 1.0f, 1.0f, 0.0f);             /* w: the cone's width */
  s.absorption = (float4)(0.0f, 0.0f, 0.0f, frame.pixel_spread); /* w: its spread angle */
  s.pixel = pixel;
  s.sample = sample;
  s.depth = 0u;
  s.address = 1u;
  paths[i] = s;
}
