// Model files with their materials: a mesh through Assimp plus what its file says about
// surfaces (OBJ/MTL, 3DS, PLY, glTF 2.0), mapped onto zrak's Material
// (docs/architecture.md, "Shading model").
#pragma once

#include <string>

#include "host/scene/scene.h"

namespace zrak {

// Loads `path` as one MeshObject; its materials and textures are appended to `scene` (a
// texture file already in scene.textures is reused) and triangle_material points at them.
// Errors are InputErrors naming the file (and the texture file when that is what failed).
MeshObject load_model(const std::string& path, Scene& scene);

}  // namespace zrak
