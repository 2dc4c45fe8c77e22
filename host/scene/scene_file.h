// Any file a user may hand `zrak render`: a JSON scene (docs/scene-format.md), an OBJ that
// follows the thesis's naming convention, or a single model, which becomes a scene of its
// own: its materials, a camera framing it from the front and a little above, a white point
// light above it, default settings.
#pragma once

#include <string>

#include "host/scene/scene.h"

namespace zrak {

Scene load_scene(const std::string& path);

}  // namespace zrak
