// Any file a user may hand `zrak render`: a JSON scene (docs/scene-format.md), an OBJ that
// follows the thesis's naming convention, or a single model, which becomes a scene of its
// own: its materials, the default view of default_view.h (a three-quarter front camera, a key
// and a fill light, a sky), default settings.
#pragma once

#include <string>

#include "host/scene/default_view.h"
#include "host/scene/scene.h"

namespace zrak {

struct LoadOptions {
  bool strict = false;  // Scene::strict: a missing or unreadable model texture is an error
  ViewAngles view;      // where a bare model's camera stands
};

Scene load_scene(const std::string& path, const LoadOptions& options = {});

}  // namespace zrak
