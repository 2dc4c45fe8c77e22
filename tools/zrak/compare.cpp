// `zrak compare A B`: how far two images of the same size are apart, channel by channel, in
// the linear values zrak renders (a PFM or EXR compares exactly; a PNG's 8-bit values are
// decoded first). It needs nothing but zrak itself for PNG and PFM, so that the GPU check
// (tools/gpu-check.sh) can compare a GPU's render with PoCL's on a machine without packages.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "host/core/check.h"
#include "host/core/image_io.h"
#include "tools/zrak/commands.h"

namespace zrak::cli {

int run_compare(const CompareOptions& o) {
  int wa = 0, ha = 0, wb = 0, hb = 0;
  const std::vector<float> a = read_image(o.a, wa, ha);
  const std::vector<float> b = read_image(o.b, wb, hb);
  if (wa != wb || ha != hb)
    throw Error(o.a + " is " + std::to_string(wa) + "x" + std::to_string(ha) + ", " + o.b + " is " +
                std::to_string(wb) + "x" + std::to_string(hb) + ": images of different sizes do not compare");

  // Per pixel the largest of its three channels' absolute differences. Two NaNs are the same
  // value; a NaN or infinity against anything else is a difference, counted apart, because it
  // has no size.
  const size_t pixels = size_t(wa) * size_t(ha);
  size_t differing = 0, above_small = 0, above_large = 0, non_finite_a = 0, non_finite_b = 0, worst = 0;
  double largest = 0.0, sum = 0.0;
  double largest_channel[3] = {0.0, 0.0, 0.0};
  for (size_t p = 0; p < pixels; ++p) {
    double pixel_diff = 0.0;
    bool differs = false;
    for (int c = 0; c < 3; ++c) {
      const float x = a[p * 3 + c], y = b[p * 3 + c];
      non_finite_a += !std::isfinite(x);
      non_finite_b += !std::isfinite(y);
      if (std::isnan(x) && std::isnan(y)) continue;
      if (x == y) continue;
      differs = true;
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      const double d = std::abs(double(x) - double(y));
      pixel_diff = std::max(pixel_diff, d);
      largest_channel[c] = std::max(largest_channel[c], d);
      sum += d;
    }
    differing += differs;
    above_small += pixel_diff > 1e-4;
    above_large += pixel_diff > 1e-2;
    if (pixel_diff > largest) largest = pixel_diff, worst = p;
  }

  std::printf("zrak compare: %s vs %s, %dx%d\n", o.a.c_str(), o.b.c_str(), wa, ha);
  std::printf("  largest difference: %.6g (R %.6g, G %.6g, B %.6g)", largest, largest_channel[0], largest_channel[1],
              largest_channel[2]);
  if (largest > 0.0) {
    const float* pa = &a[worst * 3];
    const float* pb = &b[worst * 3];
    std::printf(" at pixel (%zu, %zu): %.6g %.6g %.6g vs %.6g %.6g %.6g", worst % size_t(wa), worst / size_t(wa), pa[0],
                pa[1], pa[2], pb[0], pb[1], pb[2]);
  }
  std::printf("\n  mean difference: %.6g per channel value\n", sum / double(pixels * 3));
  std::printf("  pixels differing: %zu of %zu (%.3f %%); by more than 1e-4: %zu, by more than 1e-2: %zu\n", differing,
              pixels, 100.0 * double(differing) / double(pixels), above_small, above_large);
  if (non_finite_a + non_finite_b > 0)
    std::printf("  NaN or infinite channel values: %zu in %s, %zu in %s\n", non_finite_a, o.a.c_str(), non_finite_b,
                o.b.c_str());
  return 0;
}

}  // namespace zrak::cli
