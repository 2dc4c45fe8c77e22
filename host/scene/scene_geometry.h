// Geometry as a kd-tree sees it: mesh objects baked by their world_from_object into one
// mesh, the spheres, and per primitive its material — triangles first, then spheres, the
// ids build_kdtree(mesh, spheres) gives them. The scene's static geometry is baked into world
// space; a sub-scene's into its own space (its instances place it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/scene/mesh.h"
#include "host/scene/scene.h"

namespace zrak {

struct SceneGeometry {
  Mesh mesh;                       // positions and normals in world space, UVs as they were
  std::vector<Sphere3> spheres;    // in world space
  std::vector<uint32_t> material;  // per primitive id: index into Scene::materials
  std::vector<uint32_t> object;    // per primitive id: the MeshObject's index, or for a
                                   // sphere Scene::meshes.size() + its index in Scene::spheres

  size_t primitive_count() const { return mesh.triangle_count() + spheres.size(); }
};

// Positions by world_from_object, normals by its inverse transpose (renormalised); a mirroring
// transform (negative determinant) keeps triangles facing the same way by swapping two
// vertices. Throws Error when a transform is singular or the ids would not fit 32 bits.
SceneGeometry bake_scene_geometry(const Scene& scene);  // Scene::meshes and Scene::spheres
SceneGeometry bake_geometry(const std::vector<MeshObject>& meshes, const std::vector<Sphere>& spheres,
                            const std::string& source);

}  // namespace zrak
