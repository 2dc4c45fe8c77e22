// zrak's JSON scene format (docs/scene-format.md). Errors: InputError with the file, line and
// column for malformed JSON; the key path and a suggestion ("did you mean 'radius'?") for an
// unknown key; the element for a bad value (negative radius, η <= 0, NaN, …).
#pragma once

#include <string>

#include "host/scene/scene.h"

namespace zrak {

Scene load_scene_json(const std::string& path);

}  // namespace zrak
