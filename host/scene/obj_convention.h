// The thesis's OBJ scene convention: in one OBJ file, objects whose names end in `OBJ3D`
// are drawn; `…PointLight`, `…AreaLight`, `…SphereLight` and `…CircleLight` objects define
// lights from their geometry and their material's colour; `…BBox` objects are the boxes of
// sub-scenes (kept for moving content). The exact rules are in docs/scene-format.md.
#pragma once

#include <string>

#include "host/scene/scene.h"

namespace zrak {

// True when some object name in the OBJ file ends in one of the convention's suffixes.
bool uses_obj_convention(const std::string& path);

Scene load_obj_convention(const std::string& path);

}  // namespace zrak
