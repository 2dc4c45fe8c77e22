// A scene and what moves in it, whatever file it came from: a BART AFF file (its animated
// transforms and camera), a character (MS3D, glTF: its skeleton's rigid parts), or a static
// scene (nothing moves). apply(t) writes the instances, the camera and the lights for time t;
// the renderer then takes them (Renderer::set_instances / set_camera / set_lights).
//
//   AnimatedScene a = load_animated_scene("scenes/bart/robots/aff/robots.aff");
//   Renderer renderer(cl, a.scene);
//   for (int f = 0; f < a.frame_count; ++f) {
//     a.apply(a.frame_time(f));
//     renderer.update_sub_scenes(a.scene.sub_scenes, a.deforming);  // vertices that moved
//     renderer.set_instances(a.scene.instances);
//     renderer.set_camera(a.scene.camera);
//     renderer.set_lights(a.scene.lights);
//     renderer.render(a.scene.settings);
//   }
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "host/anim/animation.h"
#include "host/anim/character_import.h"
#include "host/scene/scene.h"
#include "host/scene/scene_file.h"

namespace zrak {

struct AffScene;

// A character placed in a scene: each rigid part is one sub-scene under one instance whose
// transform is world_from_character × the part's node's world matrix at time t.
struct PlacedCharacter {
  std::string name;
  Character character;
  glm::mat4 world_from_character{1.0f};
  std::vector<int> part_node;  // per part
  size_t first_instance = 0;   // the parts' instances are scene.instances[first_instance …]
  // Skinning::kSmooth: the skinned meshes, all in one deforming sub-scene (MeshObject k is
  // skins[k], skinned in the character's space), placed by world_from_character; -1: none.
  std::vector<SkinnedMesh> skins;
  int skin_sub_scene = -1;
  size_t skin_instance = 0;
};

class AnimatedScene {
 public:
  Scene scene;
  // Frame i of the animation is at frame_time(i); a static scene has one frame at 0.
  double start_time = 0.0, end_time = 0.0;
  int frame_count = 1;
  std::vector<PlacedCharacter> characters;
  // Sub-scenes whose vertices apply(t) rewrites (same topology every frame): BART's animated
  // triangles (`tpa`), characters' smooth skins. The renderer rebuilds their kd-trees each
  // frame (Renderer::update_sub_scenes).
  std::vector<uint32_t> deforming;

  AnimatedScene();
  ~AnimatedScene();
  AnimatedScene(AnimatedScene&&) noexcept;
  AnimatedScene& operator=(AnimatedScene&&) noexcept;

  bool animated() const;
  double frame_time(int frame) const;
  void apply(double seconds);

  // Adds a character's parts to `scene` as sub-scenes + instances, posed at the start time:
  // rigid parts only (Skinning::kRigid), or its skinned meshes as one deforming sub-scene
  // (kSmooth, linear blend skinning; character_import.h). It plays `clip` (a name; or
  // clip_index when the name is empty; or the first clip) in a loop, or with `cycle` every
  // clip in turn.
  void add_character(const std::string& name, const std::string& path, const glm::mat4& world_from_character,
                     const std::string& clip = "", int clip_index = -1, bool cycle = false,
                     Skinning skinning = Skinning::kRigid);

  // The AFF animation behind `scene`, when it came from an AFF file.
  std::unique_ptr<AffScene> aff;
};

// .aff: BART; .ms3d, .glb, .gltf, a .3ds with keyframer tracks: a character alone, framed by
// the camera and lit; .json:
// the scene with its "characters"; anything else load_scene() reads: a static scene.
// `skinning`: how characters' skinned meshes move (rigid parts or smooth skins).
AnimatedScene load_animated_scene(const std::string& path, const LoadOptions& options = {},
                                  Skinning skinning = Skinning::kRigid);

}  // namespace zrak
