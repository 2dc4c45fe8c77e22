// zrak's JSON scene format (docs/scene-format.md). Errors: InputError with the file, line and
// column for malformed JSON; the key path and a suggestion ("did you mean 'radius'?") for an
// unknown key; the element for a bad value (negative radius, η <= 0, NaN, …).
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "host/scene/scene.h"

namespace zrak {

// strict: Scene::strict from the start (a scene's own "strict": true also sets it).
Scene load_scene_json(const std::string& path, bool strict = false);

// One entry of a scene file's "characters" array, parsed and checked but not loaded: the
// model file exists, the transform is affine, finite and invertible. Whoever animates the
// scene loads `model` (host/anim/character_import.h) and plays the clip.
struct CharacterSpec {
  std::string name;                   // "name", default the model file's stem; unique
  std::string model;                  // the model file, resolved against the scene file's folder
  std::string clip;                   // "clip" given by name; "" when absent or given by index
  int clip_index = -1;                // "clip" given by index (>= 0); -1 otherwise
  bool cycle = true;                  // "cycle": the clip loops (default true)
  glm::mat4 world_from_object{1.0f};  // "transform" or "matrix"
  std::string file;                   // the scene file it is written in (as reached)
  long line = 0;                      // its line there (0 when unknown), for later errors
};

// Everything a scene file says: the Scene (sub_scenes and instances included) and the
// characters, in file order (includes first, as for objects).
struct SceneFile {
  Scene scene;
  std::vector<CharacterSpec> characters;
};

// As load_scene_json, with the characters. load_scene_json(path) is
// load_scene_json_full(path).scene: it checks the characters too.
SceneFile load_scene_json_full(const std::string& path, bool strict = false);

}  // namespace zrak
