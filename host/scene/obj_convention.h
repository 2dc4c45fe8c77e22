// The thesis's OBJ scene convention: in one OBJ file, objects whose names end in `OBJ3D`
// are drawn; `…PointLight`, `…AreaLight`, `…SphereLight` and `…CircleLight` objects define
// lights from their geometry and their material's colour; `…BBox` objects are the boxes of
// sub-scenes: the OBJ3D objects wholly inside a box (innermost box wins) become a SubScene in
// the box's space (centre at the origin) placed by an Instance at the box's centre; objects in
// no box stay static. The exact rules are at the top of obj_convention.cpp and in
// docs/scene-format.md.
#pragma once

#include <string>

#include "host/scene/scene.h"

namespace zrak {

// True when some object name in the OBJ file ends in one of the convention's suffixes.
bool uses_obj_convention(const std::string& path);

// strict: Scene::strict (a missing or unreadable texture is an error).
Scene load_obj_convention(const std::string& path, bool strict = false);

}  // namespace zrak
