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
#include "tools/zrak/ray_file.h"

namespace zrak::cli {
namespace {

// Rays go to the device in batches of this many (128 MiB of rays).
constexpr size_t kTraceBatch = size_t(1) << 22;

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
