// `zrak trace`: ray queries from a file, hits to a file (README, "zrak trace file formats").
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "host/accel/kdtree.h"
#include "host/cl/context.h"
#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/math.h"
#include "host/render/ray_tracer.h"
#include "host/scene/mesh.h"
#include "tools/zrak/commands.h"

namespace zrak::cli {
namespace {

// Rays go to the device in batches of this many (128 MiB of rays).
constexpr size_t kTraceBatch = size_t(1) << 22;

std::vector<DevRay> read_rays(const std::string& path) {
  static_assert(sizeof(DevRay) == 32, "RAYS.bin records are 8 float32");
  const std::vector<char> bytes = read_file(path);
  if (bytes.size() % sizeof(DevRay) != 0)
    throw InputError(path, "size " + std::to_string(bytes.size()) +
                               " bytes is not a multiple of 32 (8 float32 per ray: ox oy oz tmin dx dy dz tmax)");
  std::vector<DevRay> rays(bytes.size() / sizeof(DevRay));
  if (!rays.empty()) std::memcpy(rays.data(), bytes.data(), bytes.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    const DevRay& r = rays[i];
    const float v[8] = {r.org_tmin.x, r.org_tmin.y, r.org_tmin.z, r.org_tmin.w,
                        r.dir_tmax.x, r.dir_tmax.y, r.dir_tmax.z, r.dir_tmax.w};
    for (int k = 0; k < 8; ++k) {
      // tmax may be +infinity; everything else must be a finite number.
      const bool ok = k == 7 ? !std::isnan(v[k]) : std::isfinite(v[k]);
      if (!ok) {
        static const char* names[8] = {"ox", "oy", "oz", "tmin", "dx", "dy", "dz", "tmax"};
        throw InputError(path, "ray " + std::to_string(i) + ": " + names[k] + " is " + std::to_string(v[k]) +
                                   " (expected a finite number" + (k == 7 ? " or +inf" : "") + ")");
      }
    }
    if (v[4] == 0.0f && v[5] == 0.0f && v[6] == 0.0f)
      throw InputError(path, "ray " + std::to_string(i) + ": direction is (0, 0, 0)");
    if (v[3] < 0.0f)
      throw InputError(path, "ray " + std::to_string(i) + ": tmin is " + std::to_string(v[3]) +
                                 " (expected tmin >= 0: hits behind the origin are not searched)");
    if (v[7] == -kInfinity) throw InputError(path, "ray " + std::to_string(i) + ": tmax is -inf");
  }
  return rays;
}

}  // namespace

int run_trace(const TraceOptions& o) {
  check_writable_path(o.out);
  const Mesh mesh = load_mesh(o.mesh);
  const std::vector<DevRay> rays = read_rays(o.rays);
  const KdTree tree = build_kdtree(mesh);
  ClContext cl(select_device(o.device));
  RayTracer tracer(cl, mesh, tree);

  std::vector<DevHit> hits;
  std::vector<zk_u32> occluded;
  double seconds = 0.0;
  size_t hit_count = 0;
  for (size_t first = 0; first < rays.size(); first += kTraceBatch) {
    const size_t n = std::min(kTraceBatch, rays.size() - first);
    tracer.upload_rays(std::vector<DevRay>(rays.begin() + first, rays.begin() + first + n));
    if (o.any) {
      seconds += tracer.run_occluded();
      const std::vector<zk_u32> part = tracer.download_occluded();
      occluded.insert(occluded.end(), part.begin(), part.end());
    } else {
      seconds += tracer.run_closest();
      const std::vector<DevHit> part = tracer.download_hits();
      hits.insert(hits.end(), part.begin(), part.end());
    }
  }
  if (o.any) {
    for (zk_u32 b : occluded) hit_count += b;
    write_file_atomic(o.out, occluded.data(), occluded.size() * sizeof(zk_u32));
  } else {
    for (const DevHit& h : hits) hit_count += h.id != ZK_MISS;
    write_file_atomic(o.out, hits.data(), hits.size() * sizeof(DevHit));
  }
  std::printf("zrak trace: %zu rays (%s), %zu %s, %.2f ms on the device (%.2f Mrays/s), %s\n", rays.size(),
              o.any ? "any hit" : "closest hit", hit_count, o.any ? "occluded" : "hits", seconds * 1e3,
              seconds > 0 ? rays.size() / seconds * 1e-6 : 0.0, cl.device().name.c_str());
  return 0;
}

}  // namespace zrak::cli
