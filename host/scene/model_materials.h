// Internal to host/scene: Assimp materials as zrak Materials, shared by load_model (model.h)
// and load_obj_convention (obj_convention.h). The mapping is documented in model.cpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <assimp/scene.h>

#include "host/scene/scene.h"

namespace zrak {

// Appends to scene.materials the materials that `assimp_material` (an Assimp material index
// per triangle) uses, in Assimp's order, named "<file name>:<material name>", loading their
// textures into scene.textures; returns the scene material index per triangle.
std::vector<uint32_t> append_model_materials(const std::string& model_path, const aiScene& ai,
                                             const std::vector<uint32_t>& assimp_material,
                                             Scene& scene);

}  // namespace zrak
