// `zrak render`: for now a ray-cast of a model shaded by |N·V| (the Whitted renderer of
// issue #3 replaces the shading; the camera and the output path stay).
#include <chrono>
#include <cmath>
#include <cstdio>

#include "host/accel/kdtree.h"
#include "host/accel/triangle_wald.h"
#include "host/cl/context.h"
#include "host/core/file_io.h"
#include "host/core/image_io.h"
#include "host/render/ray_sets.h"
#include "host/render/ray_tracer.h"
#include "host/scene/mesh.h"
#include "tools/zrak/commands.h"

namespace zrak::cli {

int run_render(const RenderOptions& o) {
  using Clock = std::chrono::steady_clock;
  check_writable_path(o.out);
  const auto t0 = Clock::now();
  const Mesh mesh = load_mesh(o.input);
  const auto t1 = Clock::now();
  const KdTree tree = build_kdtree(mesh);
  ClContext cl(select_device(o.device));
  RayTracer tracer(cl, mesh, tree);
  const auto t2 = Clock::now();

  const PinholeCamera camera = frame_bounds(mesh.bounds(), o.width, o.height);
  std::vector<uint32_t> pixel_of_ray;
  const std::vector<DevRay> rays = primary_rays(camera, &pixel_of_ray);
  tracer.upload_rays(rays);
  const double trace_s = tracer.run_closest();
  const std::vector<DevHit> hits = tracer.download_hits();

  // Interpolated shading normal where the mesh has normals, the face normal otherwise.
  std::vector<float> rgb(3 * rays.size(), 0.0f);
  size_t hit_count = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    const DevHit& h = hits[i];
    float* px = &rgb[3 * static_cast<size_t>(pixel_of_ray[i])];
    if (h.id == ZK_MISS) {
      px[0] = 0.02f;
      px[1] = 0.02f;
      px[2] = 0.03f;
      continue;
    }
    ++hit_count;
    const Vec3 d = glm::normalize(ray_dir(rays[i]));
    Vec3 n = facing_normal(mesh, h.id, d);
    if (!mesh.normals.empty()) {
      const glm::uvec3 tri = mesh.triangles[h.id];
      const Vec3 s = (1.0f - h.u - h.v) * mesh.normals[tri[0]] + h.u * mesh.normals[tri[1]] + h.v * mesh.normals[tri[2]];
      if (glm::dot(s, s) > 0.0f) n = glm::normalize(s);
    }
    const float shade = std::fabs(glm::dot(n, d));
    for (int c = 0; c < 3; ++c) px[c] = shade;
  }
  write_image(o.out, o.width, o.height, rgb);

  const double load_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  const double setup_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  std::printf("zrak render: %s, %zu triangles, %dx%d → %s\n", o.input.c_str(), mesh.triangle_count(), o.width, o.height,
              o.out.c_str());
  std::printf("  load %.1f ms, kd-tree + device setup %.1f ms (build %.1f ms), trace %.2f ms: %.2f Mrays/s, "
              "%zu of %zu rays hit, on %s\n",
              load_ms, setup_ms, tree.stats.build_ms, trace_s * 1e3, rays.size() / trace_s * 1e-6, hit_count,
              rays.size(), cl.device().name.c_str());
  return 0;
}

}  // namespace zrak::cli
