#include "host/scene/scene_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/scene/model.h"
#include "host/scene/obj_convention.h"
#include "host/scene/scene_json.h"

namespace zrak {

Scene load_scene(const std::string& path, const LoadOptions& options) {
  const std::string ext = lower_extension(path);
  if (ext == ".json") return load_scene_json(path, options.strict);
  if (ext == ".obj" && uses_obj_convention(path)) return load_obj_convention(path, options.strict);
  // Never a model for Assimp to guess at ("No suitable reader", "OBJ: invalid face index").
  if (ext == ".aff")
    throw InputError(path, "an AFF (BART) animation: load it with load_animated_scene (host/animated/animated_scene.h)");

  Scene scene;
  scene.source = path;
  scene.strict = options.strict;
  scene.meshes.push_back(load_model(path, scene));
  frame_model(scene, scene.meshes.back().mesh.bounds(), model_axes(path), options.view);
  return scene;
}

}  // namespace zrak
