// How a frame's camera rays were shared among several devices (Renderer, "Several devices"
// in docs/architecture.md), as `zrak render`, `zrak bench --scene` and `--demos` print it.
#pragma once

#include <string>
#include <vector>

#include "host/render/renderer.h"
#include "tools/zrak/bench_stats.h"

namespace zrak::cli {

// Adds one frame's shares to a running total over frames of the same renderer.
inline void add_shares(std::vector<DeviceShare>& total, const std::vector<DeviceShare>& frame) {
  if (total.size() != frame.size()) {
    total = frame;
    return;
  }
  for (size_t i = 0; i < total.size(); ++i) {
    total[i].batches += frame[i].batches;
    total[i].camera_rays += frame[i].camera_rays;
    total[i].device_ms += frame[i].device_ms;
  }
}

// Device i's part of the camera rays, in percent.
inline double share_percent(const std::vector<DeviceShare>& shares, size_t i) {
  size_t all = 0;
  for (const DeviceShare& s : shares) all += s.camera_rays;
  return all > 0 ? 100.0 * static_cast<double>(shares[i].camera_rays) / static_cast<double>(all) : 0.0;
}

// "52.0/48.0": each device's percentage of the camera rays, in the renderer's order.
inline std::string share_percentages(const std::vector<DeviceShare>& shares) {
  std::string out;
  for (size_t i = 0; i < shares.size(); ++i) out += (i ? "/" : "") + format("%.1f", share_percent(shares, i));
  return out;
}

// "device 0 (pthread-haswell-AMD EPYC) 52.0% in 13 batches, 120.3 ms; device 1 (…) …".
inline std::string describe_shares(const std::vector<DeviceShare>& shares) {
  std::string out;
  for (size_t i = 0; i < shares.size(); ++i)
    out += (i ? "; " : "") + format("device %d (%s) %.1f%% in %d batch%s, %.1f ms", shares[i].index,
                                    shares[i].name.c_str(), share_percent(shares, i), shares[i].batches,
                                    shares[i].batches == 1 ? "" : "es", shares[i].device_ms);
  return out;
}

}  // namespace zrak::cli
