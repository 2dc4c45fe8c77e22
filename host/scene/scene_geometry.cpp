#include "host/scene/scene_geometry.h"

#include <cmath>
#include <limits>

#include "host/core/check.h"

namespace zrak {

SceneGeometry bake_scene_geometry(const Scene& scene) { return bake_geometry(scene.meshes, scene.spheres, scene.source); }

SceneGeometry bake_geometry(const std::vector<MeshObject>& meshes, const std::vector<Sphere>& spheres,
                            const std::string& source) {
  SceneGeometry g;
  g.mesh.source = source;
  size_t triangles = 0;
  for (const MeshObject& o : meshes) triangles += o.mesh.triangle_count();
  if (triangles + spheres.size() >= std::numeric_limits<uint32_t>::max())
    throw Error(source + ": " + std::to_string(triangles + spheres.size()) +
                " primitives: more than 32-bit ids can number");
  const bool any_uvs = [&] {
    for (const MeshObject& o : meshes)
      if (!o.mesh.uvs.empty()) return true;
    return false;
  }();
  const bool any_tangents = [&] {
    for (const MeshObject& o : meshes)
      if (!o.mesh.tangents.empty()) return true;
    return false;
  }();

  for (size_t oi = 0; oi < meshes.size(); ++oi) {
    const MeshObject& o = meshes[oi];
    const glm::mat4& m = o.world_from_object;
    const glm::mat3 linear(m);
    const float det = glm::determinant(linear);
    if (!(std::fabs(det) > 0.0f) || !std::isfinite(det))
      throw Error(source + ": object '" + o.name + "': its transform is singular (determinant " +
                  std::to_string(det) + ")");
    const glm::mat3 normal_from_object = glm::transpose(glm::inverse(linear));
    ZK_ASSERT(o.triangle_material.empty() || o.triangle_material.size() == o.mesh.triangle_count(),
              "one material per triangle");

    const uint32_t base = static_cast<uint32_t>(g.mesh.positions.size());
    for (size_t v = 0; v < o.mesh.positions.size(); ++v) {
      g.mesh.positions.push_back(Vec3(m * Vec4(o.mesh.positions[v], 1.0f)));
      if (!within_coordinate_limit(g.mesh.positions.back()))  // NaN fails too
        throw Error(source + ": object '" + o.name + "': its transform puts vertex " + std::to_string(v) +
                    " beyond ±1e18 (zrak's limit on coordinates: |x| <= 1e18)");
      if (!o.mesh.normals.empty()) {
        const Vec3 n = normal_from_object * o.mesh.normals[v];
        g.mesh.normals.push_back(glm::dot(n, n) > 0.0f ? glm::normalize(n) : n);
      } else {
        g.mesh.normals.push_back(Vec3(0.0f));  // none: the renderer falls back to the face normal
      }
      if (any_uvs) g.mesh.uvs.push_back(o.mesh.uvs.empty() ? Vec2(0.0f) : o.mesh.uvs[v]);
      if (any_tangents) {
        // A tangent is a direction on the surface: it goes by the transform itself; a mirror
        // turns the handedness (the bitangent is w · (n × t) in either space).
        Vec4 t(0.0f);
        if (!o.mesh.tangents.empty()) {
          const Vec3 tw = linear * Vec3(o.mesh.tangents[v]);
          if (glm::dot(tw, tw) > 0.0f && std::isfinite(glm::dot(tw, tw)))
            t = Vec4(glm::normalize(tw), det < 0.0f ? -o.mesh.tangents[v].w : o.mesh.tangents[v].w);
        }
        g.mesh.tangents.push_back(t);
      }
    }
    for (size_t t = 0; t < o.mesh.triangle_count(); ++t) {
      glm::uvec3 tri = o.mesh.triangles[t] + glm::uvec3(base);
      if (det < 0.0f) std::swap(tri[1], tri[2]);  // a mirror would turn the winding over
      g.mesh.triangles.push_back(tri);
      g.material.push_back(o.triangle_material.empty() ? 0u : o.triangle_material[t]);
      g.object.push_back(static_cast<uint32_t>(oi));
    }
    g.mesh.degenerate_count += o.mesh.degenerate_count;
  }

  for (size_t si = 0; si < spheres.size(); ++si) {
    const Sphere& s = spheres[si];
    g.spheres.push_back({s.center, s.radius});
    g.material.push_back(s.material);
    g.object.push_back(static_cast<uint32_t>(meshes.size() + si));
  }
  return g;
}

}  // namespace zrak
