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

Scene load_scene(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".json") return load_scene_json(path);
  if (ext == ".obj" && uses_obj_convention(path)) return load_obj_convention(path);
  // Never a model for Assimp to guess at ("No suitable reader", "OBJ: invalid face index").
  if (ext == ".aff")
    throw InputError(path, "an AFF (BART) animation: load it with load_animated_scene (host/animated/animated_scene.h)");

  Scene scene;
  scene.source = path;
  scene.meshes.push_back(load_model(path, scene));
  const Bounds3 bounds = scene.meshes.back().mesh.bounds();
  scene.camera = camera_framing(bounds, Vec3(0.0f, -0.25f, -1.0f));
  // A white point light above and in front (the benchmark's light), so a model is lit.
  Light light;
  light.name = "default";
  light.position = bounds.center() + Vec3(0.3f, 1.5f, 0.2f) * (0.5f * glm::length(bounds.extent()));
  scene.lights.push_back(light);
  return scene;
}

}  // namespace zrak
