// Scene + trees → the Dev* arrays the device reads. The only host code besides kernels/
// that knows the device layout (DESIGN §2).
#pragma once

#include <vector>

#include "host/accel/kdtree.h"
#include "host/scene/mesh.h"
#include "host/scene/scene.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

// The record of every primitive, indexed by id: the mesh's triangles (Wald's records;
// degenerate ones never hit), then the spheres.
std::vector<DevPrimitive> flatten_primitives(const Mesh& mesh, const std::vector<Sphere3>& spheres = {});

// What the device reads: one record per leaf entry, in the tree's leaf order, each with its
// triangle id in b.w. A leaf's triangles then lie side by side, one load each, no index list.
std::vector<DevPrimitive> flatten_leaf_primitives(const std::vector<DevPrimitive>& by_id, const KdTree& tree);

DevKdInfo flatten_kd_info(const KdTree& tree);

// Every texture in one float buffer, with a descriptor each (same order as `textures`).
struct DevTextureSet {
  std::vector<DevTexture> descriptors;
  std::vector<float> texels;
};
DevTextureSet flatten_textures(const std::vector<Texture>& textures);

// One DevMaterial per material, same order; texture indices as in Scene::textures.
std::vector<DevMaterial> flatten_materials(const std::vector<Material>& materials);

}  // namespace zrak
