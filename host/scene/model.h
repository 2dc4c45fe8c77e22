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
// Missing or unreadable textures are not errors unless scene.strict: see texture_unusable.
MeshObject load_model(const std::string& path, Scene& scene);

// The file a model's texture name `written` means, or "" when there is none. Looked up as
// written ('\' read as '/'), relative to the model's directory; then by its bare name beside
// the model (a model naming "data/Wood.bmp" or "C:\art\Wood.bmp" with Wood.bmp beside it);
// each, when the exact name does not exist, letter-case-blind in its directory. `looked`, when
// given, gets the paths tried, for a message.
std::string find_model_texture(const std::string& model_path, const std::string& written,
                               std::string* looked = nullptr);

// A texture a model names that is missing or unreadable (`what` says which and why): with
// scene.strict an InputError naming `model_path`; otherwise a warning, and the material
// parameter keeps its constant value.
void texture_unusable(const Scene& scene, const std::string& model_path, const std::string& what);

}  // namespace zrak
