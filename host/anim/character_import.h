// Characters from files, through Assimp 5.2: MilkShape 3D (.ms3d), glTF 2.0 (.gltf, .glb),
// 3DS keyframes as far as Assimp exposes them, and any other format whose Assimp import has a
// node tree with animations or bones.
//
// Skeleton: every Assimp node, depth first (parents before children), rest transform = the
// node's transformation decomposed into T, R, S.
// Clips: Assimp's animations, key times in ticks / mTicksPerSecond (0 means 25, Assimp's
// convention; MS3D gives its frame rate, one tick per frame, keys from frame 1), linear. For
// glTF the samplers are read from the file (gltf_channels.h) so STEP and CUBICSPLINE stay exact.
// A file with one long take names its clips in a sidecar "<model file>.clips.json":
//   {"frames_per_second": 30, "clips": [{"name": "walk", "frames": [2, 14]}, …]}
// each clip plays frames first … last of the take (MS3D frame f is at f / fps seconds).
//
// Rigid parts (the 2010 thesis's method, for ray tracing without re-building per frame):
//   - A skinned mesh is cut along its bones: each triangle goes to the bone with the largest
//     total weight over its three vertices (ties: the lower node index), its vertices moved
//     into that bone's space by the bone's inverse bind matrix (aiBone::mOffsetMatrix), so
//     world_from_object = the bone's world matrix at time t places it. A triangle none of
//     whose vertices has a weight stays with the mesh's node, like an unskinned mesh.
//   - An unskinned mesh is a part of the node it hangs on, in that node's space.
//   - One SubScene per node that gets triangles (named after the node), one MeshObject in it
//     per source mesh; materials and textures are appended to the Scene as load_model does.
//   What this loses for blended skins: a vertex weighted to several bones is carried rigidly
//   by one of them, so where a skin blends across a joint the triangles of the two sides
//   separate when the joint bends — cracks open on the outside of the bend and the sides
//   interpenetrate on the inside — and nothing stretches: the smooth bulge of a blended
//   elbow or shoulder becomes two rigid pieces. Files skinned to one bone per vertex (MS3D's
//   classic format) lose nothing but the look of such joints. Morph targets are ignored.
#pragma once

#include <string>
#include <vector>

#include "host/anim/animation.h"
#include "host/scene/scene.h"

namespace zrak {

// Smooth skins (Skinning::kSmooth), linear blend skinning: a skinned mesh stays whole, and
// each frame every vertex goes to p' = Σ_i w_i · M_i · p with M_i = world_from_node(bone_i, t)
// · offset_i (aiBone::mOffsetMatrix, the inverse bind matrix: glTF's JOINTS_0/WEIGHTS_0, 4
// influences; MS3D's one bone per vertex, or the up to 4 weighted ones of its 1.8.x extra
// section as far as Assimp reads them), the weights divided by their sum; its normal to
// normalize(Σ_i w_i · inverse-transpose(M_i) · n). A vertex without weights follows its
// mesh's node (M = world_from_node(node, t)), as the rigid split keeps such triangles.
// Positions in the character's space (the skeleton's world); the renderer rebuilds the skin's
// kd-tree every frame (AnimatedScene::deforming).
enum class Skinning { kRigid, kSmooth };
// `--skinning`'s default (README: smooth keeps the robot demo's frame rate close to rigid's).
constexpr Skinning kDefaultSkinning = Skinning::kSmooth;
// "rigid" or "smooth"; anything else is an Error naming both.
Skinning parse_skinning(const std::string& name);

struct SkinnedMesh {
  std::string name;
  Mesh bind;                              // the file's vertices (mesh space), UVs and triangles
  std::vector<uint32_t> triangle_material;  // per triangle: index into Scene::materials
  int host_node = 0;                      // the node the mesh hangs on
  std::vector<int> bone_node;             // per bone: its skeleton node
  std::vector<glm::mat4> bone_offset;     // per bone: bone space from mesh space
  std::vector<uint32_t> first_influence;  // per vertex + 1: its influences' range
  std::vector<std::pair<uint32_t, float>> influences;  // (bone, weight), weights summing to 1

  // The vertices at `pose` (world_from_node per node) into out.positions / out.normals
  // (resized to the bind mesh's vertex count; normals zero where the file has none).
  void skin(const std::vector<glm::mat4>& pose, Mesh& out) const;
};

// The pieces of a character: parts[i] moves rigidly with skeleton node part_node[i]; skins
// (Skinning::kSmooth only) are the skinned meshes, whole.
struct CharacterParts {
  std::vector<SubScene> parts;
  std::vector<int> part_node;
  std::vector<SkinnedMesh> skins;
};

// Loads `path`'s skeleton and clips; with `parts`, also its meshes: cut into rigid parts
// (kRigid), or skinned meshes kept whole as skins and the unskinned ones as rigid parts
// (kSmooth); their materials and textures appended to `scene`. Bad input — unreadable,
// truncated or malformed file, a file with neither animation nor skinned mesh — is an
// InputError naming the file.
Character load_character(const std::string& path, Scene& scene, CharacterParts* parts = nullptr,
                         Skinning skinning = Skinning::kRigid);

// Clips cut from one take by frame ranges: clip i plays take time [first / fps, last / fps].
struct FrameRange {
  std::string name;
  double first = 0.0, last = 0.0;
};
std::vector<Clip> cut_clips(const Clip& take, const std::vector<FrameRange>& ranges,
                            double frames_per_second);

}  // namespace zrak
