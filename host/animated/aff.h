// BART's AFF animated scenes (docs/bart-format.md; scenes/bart/): the loader and
// the animation it describes.
//
//   AffScene aff = load_aff("scenes/bart/kitchen/aff/kitchen.aff");
//   Scene scene = aff.scene;                       // static part in world space + sub-scenes
//   for (int f = 0; f < aff.frame_count; ++f) {
//     aff.apply(aff.frame_time(f), scene);         // instances, camera and lights for frame f
//     render(scene);
//   }
//
// What becomes what:
// - Geometry outside every animated transform (`x name`) is baked into scene.meshes /
//   scene.spheres in world space, with the static transforms (`xs`) above it applied.
// - Every `x name` block that holds geometry of its own (not counting nested `x` blocks) is one
//   SubScene, in the block's own space (the `xs` between it and the geometry baked in), placed
//   by one Instance. An `x` block without geometry (the robots' `robot_transl1` chain) only
//   passes its transform on; it makes no sub-scene. An instance's world_from_object(t) is the
//   chain of static and animated transforms above it, evaluated at t.
// - One AFF geometry command (`m`, `p`, `pp`, `tt`, `ttp`, `c`) is one MeshObject.
// - Materials: see aff.cpp (material_from_fm); textures modulate the colour.
// - `tpa` animated triangles: every `tpa` of one space (inside one `x` block, or outside all)
//   goes into one deforming SubScene ("<x name>/tpa", or "tpa"), one MeshObject of 3 vertices
//   per triangle, placed by an instance of its own (the `x` block's transform); apply(t)
//   rewrites its vertices (AffAnimatedTriangles), the renderer rebuilds its tree each frame.
// Not supported (InputError naming the line): `visibility` keys (Instance has no way to
// hide), a sphere under a non-uniform scale.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "host/anim/kochanek_bartels.h"
#include "host/scene/scene.h"

namespace zrak {

// A `k name { … }` block: any of translation, rotation (see KbRotationSpline) and scale.
struct AffAnimation {
  std::string name;
  std::vector<KbSpline> translation, scale;    // zero or one each
  std::vector<KbRotationSpline> rotation;      // zero or one

  // T(t) · R(t) · S(t), a missing channel the identity (docs/bart-format.md, "Animation").
  glm::dmat4 matrix(double seconds) const;
};

// An `x name` block, in the order the file opens them (parents before children).
struct AffTransform {
  std::string name;
  int parent = -1;                      // index into AffScene::transforms; -1: the world
  glm::dmat4 parent_from_block{1.0};    // the `xs` chain between the parent's space and this block
  int animation = -1;                   // index into AffScene::animations; -1: identity
  int instance = -1;                    // index into Scene::instances; -1: no geometry of its own
  int tpa_instance = -1;                // the instance of its `tpa` triangles' sub-scene; -1: none
};

// One key of a `tpa` triangle: its time and its corners, in the space of the sub-scene it lies
// in (the static `xs` chain applied); normals by that chain's inverse transpose, not normalised.
struct AffTriangleKey {
  float time = 0.0f;
  Vec3 position[3];
  Vec3 normal[3];
};

// The `tpa` triangles of one space, all in scene.sub_scenes[sub_scene].meshes[0]: vertex 3i + k
// is corner k of triangle i (the triangle's indices turned over under a mirroring chain), its
// keys keys[first_key[i] … first_key[i + 1]).
struct AffAnimatedTriangles {
  uint32_t sub_scene = 0;
  std::vector<uint32_t> first_key;  // triangles + 1 entries
  std::vector<AffTriangleKey> keys;

  size_t triangle_count() const { return first_key.empty() ? 0 : first_key.size() - 1; }
};

// A `tpa` triangle at time t, as BART's reference evaluates it (docs/bart-format.md,
// "Animated triangles"): the first key's corners at or before the first time, the last's at
// or after the last time, else the linear interpolation between keys a and a + 1 with
// time_a <= t < time_a+1, normals normalised after (a zero one stays zero: the renderer then
// shades with the face normal). Keys in non-decreasing time order, at least one.
void evaluate_animated_triangle(const AffTriangleKey* keys, size_t count, double seconds, Vec3 position[3],
                                Vec3 normal[3]);

// An `la name …` light that a `k name` block moves (translation only, as BART's reference).
struct AffAnimatedLight {
  int light = 0;      // index into Scene::lights
  int animation = 0;  // index into AffScene::animations
};

struct AffScene {
  Scene scene;  // at the animation's start time
  // `a start end frames`: frame i is at start + i·(end − start)/(frames − 1). Without `a`: 0, 0, 1.
  double start_time = 0.0, end_time = 0.0;
  int frame_count = 1;
  Camera view_camera;          // from `v`: where `k camera` lacks a channel, it stays this
  float hither = 1.0f;         // `v`'s near distance (zrak's camera has no near plane)
  Vec3 ambient_light{1.0f};    // `am` as in the file (scene.settings.ambient is derived: aff.cpp)
  std::vector<AffAnimation> animations;
  std::vector<AffTransform> transforms;
  std::vector<AffAnimatedLight> animated_lights;
  std::vector<AffAnimatedTriangles> animated_triangles;
  int camera_animation = -1;   // the `k camera` block; -1: the camera of `v`, static

  double frame_time(int frame) const;

  // Writes every instance's world_from_object, the camera (from `k camera`, channels it lacks
  // kept from `v`), the animated lights' positions and the `tpa` triangles' vertices for time
  // `seconds`. `scene` is this scene or a copy of it (same instances, lights, sub-scenes).
  void apply(double seconds, Scene& scene) const;

  // World from the space of transforms[index] at `seconds`.
  glm::dmat4 world_from_transform(size_t index, double seconds) const;
  // Its parent's space from the space of transforms[index] at `seconds`.
  glm::dmat4 parent_from_transform(size_t index, double seconds) const;
};

// Reads an AFF file and everything it includes (bare names, looked up beside the including
// file, then beside the root file); textures (PPM) beside the file or in ../TextureFiles/.
// Every problem is an InputError naming the file and line: truncated or malformed input,
// a non-finite number, an unknown command, a missing include or texture, unbalanced braces,
// a curve with fewer than 4 keys. A `k` block that no `x`, `la` or camera uses is only
// warned about: the Robots scene has one (`old_camera`).
AffScene load_aff(const std::string& path);

}  // namespace zrak
