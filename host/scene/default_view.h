// How a bare model (a file given to `zrak render` without a scene around it) is shown: from a
// three-quarter front view in the file's own up axis, lit by a key and a fill light placed from
// the camera, in front of a neutral sky gradient that mirrors can reflect
// (docs/scene-format.md, "A model without a scene").
#pragma once

#include <string>

#include "host/scene/scene.h"

namespace zrak {

// A file format's axes as zrak reads it (after Assimp's own conversions): the direction that
// is up and the one the model faces.
struct ModelAxes {
  Vec3 up{0.0f, 1.0f, 0.0f};
  Vec3 front{0.0f, 0.0f, 1.0f};
};

// By the file's extension: glTF +Y up, +Z front (its specification); OBJ, PLY and 3DS +Y up,
// +Z front (Assimp turns 3DS's +Z up into +Y up and its front, −Y, into +Z); MS3D +Y up, −Z
// front (the format has none: the jeep and the dwarf face −Z, other models +Z).
ModelAxes model_axes(const std::string& path);

// Where the camera stands: `azimuth` degrees from the front towards the model's right (the
// side +X is on for glTF's axes), `elevation` degrees above the horizontal.
struct ViewAngles {
  float azimuth = 30.0f, elevation = 20.0f;
};

// Gives `scene` the camera framing `bounds` from `angles` in `axes`, a key light (upper left
// of the camera) and a fill light (lower right, dimmer), and the sky gradient; the settings'
// ambient and the lights are replaced.
void frame_model(Scene& scene, const Bounds3& bounds, const ModelAxes& axes, const ViewAngles& angles = {});

// The camera as the scene file's "camera" object: {"position": …, "look_at": …, "up": …,
// "fov": …}, looking at `look_at`.
std::string camera_json(const Camera& camera, const Vec3& look_at);

}  // namespace zrak
