#include "host/render/preview.h"

#include <cmath>

#include "host/accel/triangle_wald.h"
#include "host/core/check.h"
#include "host/device/flatten.h"
#include "host/accel/ray_sets.h"
#include "host/render/ray_tracer.h"
#include "host/scene/material.h"
#include "host/scene/scene_geometry.h"

namespace zrak {
namespace {

// |N·V| × colour at a hit: the shading normal (interpolated for triangles that have vertex
// normals, the face normal otherwise, the radial one for spheres) against the view ray.
Vec3 shade(const Scene& scene, const SceneGeometry& g, const DevRay& ray, const DevHit& h) {
  const Mesh& m = g.mesh;
  Vec3 n;
  Vec2 uv(0.0f);
  if (h.id < m.triangle_count()) {
    const glm::uvec3 tri = m.triangles[h.id];
    const float w0 = 1.0f - h.u - h.v;
    n = glm::cross(m.vertex(h.id, 1) - m.vertex(h.id, 0), m.vertex(h.id, 2) - m.vertex(h.id, 0));
    const Vec3 s = w0 * m.normals[tri[0]] + h.u * m.normals[tri[1]] + h.v * m.normals[tri[2]];
    if (glm::dot(s, s) > 0.0f) n = s;
    if (!m.uvs.empty()) uv = w0 * m.uvs[tri[0]] + h.u * m.uvs[tri[1]] + h.v * m.uvs[tri[2]];
  } else {
    const Sphere3& s = g.spheres[h.id - m.triangle_count()];
    n = ray_org(ray) + h.t * ray_dir(ray) - s.center;
  }
  const float facing = std::fabs(glm::dot(glm::normalize(n), glm::normalize(ray_dir(ray))));
  return facing * evaluate_rgb(scene.materials[g.material[h.id]].color, scene.textures, uv);
}

}  // namespace

PreviewImage render_preview(ClContext& cl, const Scene& scene, int width, int height) {
  const SceneGeometry geometry = bake_scene_geometry(scene);
  if (geometry.primitive_count() == 0) throw InputError(scene.source, "the scene has nothing to draw");
  const KdTree tree = build_kdtree(geometry.mesh, geometry.spheres);
  RayTracer tracer(cl, flatten_primitives(geometry.mesh, geometry.spheres), tree);

  PreviewImage image;
  image.width = width > 0 ? width : scene.settings.width;
  image.height = height > 0 ? height : scene.settings.height;
  image.triangles = geometry.mesh.triangle_count();
  image.spheres = geometry.spheres.size();
  image.tree = tree.stats;
  std::vector<uint32_t> pixel_of_ray;
  const std::vector<DevRay> rays = primary_rays(pinhole_from(scene.camera, image.width, image.height), &pixel_of_ray);
  tracer.upload_rays(rays);
  image.trace_seconds = tracer.run_closest();
  const std::vector<DevHit> hits = tracer.download_hits();

  image.rgb.assign(3 * rays.size(), 0.0f);
  for (size_t i = 0; i < rays.size(); ++i) {
    const bool hit = hits[i].id != ZK_MISS;
    const Vec3 c = hit ? shade(scene, geometry, rays[i], hits[i]) : scene.settings.background;
    image.hits += hit;
    float* px = &image.rgb[3 * static_cast<size_t>(pixel_of_ray[i])];
    px[0] = c.x, px[1] = c.y, px[2] = c.z;
  }
  return image;
}

}  // namespace zrak
