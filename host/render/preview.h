// The preview render (`zrak render --preview`): primary rays only, each visible surface
// shaded by its material's colour (textured) times |N·V|, misses by the background; a quick
// look at a model's geometry and textures without lights. Tests check it against
// hand-computed pixels.
#pragma once

#include <vector>

#include "host/accel/kdtree.h"
#include "host/cl/context.h"
#include "host/scene/scene.h"

namespace zrak {

struct PreviewImage {
  int width = 0, height = 0;
  std::vector<float> rgb;  // linear, rows top to bottom
  size_t triangles = 0, spheres = 0, hits = 0;
  KdBuildStats tree;
  double trace_seconds = 0.0;
};

// width/height 0: the scene's settings. Throws InputError when the scene draws nothing.
PreviewImage render_preview(ClContext& cl, const Scene& scene, int width = 0, int height = 0);

}  // namespace zrak
