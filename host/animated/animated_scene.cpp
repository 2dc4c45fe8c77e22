#include "host/animated/animated_scene.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "host/anim/character_import.h"
#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/animated/aff.h"
#include "host/scene/assimp_import.h"
#include "host/scene/scene_file.h"
#include "host/scene/scene_json.h"

namespace zrak {
namespace {

constexpr double kCharacterFps = 30.0;  // frames a character's animation is cut into

// How long a character's animation runs before it repeats: its clip, or all of them.
double cycle_seconds(const Character& c) {
  if (c.clips.empty()) return 0.0;
  if (c.cycling()) {
    double total = 0.0;
    for (const Clip& clip : c.clips) total += clip.duration;
    return total;
  }
  return c.clips.at(c.playing()).duration;
}

}  // namespace

AnimatedScene::AnimatedScene() = default;
AnimatedScene::~AnimatedScene() = default;
AnimatedScene::AnimatedScene(AnimatedScene&&) noexcept = default;
AnimatedScene& AnimatedScene::operator=(AnimatedScene&&) noexcept = default;

bool AnimatedScene::animated() const { return aff != nullptr || !characters.empty(); }

double AnimatedScene::frame_time(int frame) const {
  if (frame_count <= 1) return start_time;
  return start_time + frame * (end_time - start_time) / (frame_count - 1);
}

void AnimatedScene::apply(double seconds) {
  require_finite_time(seconds, scene.source.empty() ? std::string("animated scene") : scene.source);
  if (aff) aff->apply(seconds, scene);
  for (const PlacedCharacter& pc : characters) {
    const std::vector<glm::mat4> pose = pc.character.pose(seconds);
    for (size_t p = 0; p < pc.part_node.size(); ++p)
      scene.instances[pc.first_instance + p].world_from_object =
          pc.world_from_character * pose[static_cast<size_t>(pc.part_node[p])];
    if (pc.skin_sub_scene < 0) continue;
    scene.instances[pc.skin_instance].world_from_object = pc.world_from_character;
    std::vector<MeshObject>& meshes = scene.sub_scenes[static_cast<size_t>(pc.skin_sub_scene)].meshes;
    for (size_t k = 0; k < pc.skins.size(); ++k) pc.skins[k].skin(pose, meshes[k].mesh);
  }
}

void AnimatedScene::add_character(const std::string& name, const std::string& path,
                                  const glm::mat4& world_from_character, const std::string& clip, int clip_index,
                                  bool cycle, Skinning skinning) {
  PlacedCharacter pc;
  pc.name = name;
  pc.world_from_character = world_from_character;
  CharacterParts parts;
  pc.character = load_character(path, scene, &parts, skinning);
  if (!pc.character.clips.empty()) {
    if (cycle) pc.character.cycle_all();
    else if (!clip.empty()) pc.character.play(clip);
    else if (clip_index >= 0) pc.character.play(static_cast<size_t>(clip_index));
  }
  pc.part_node = parts.part_node;
  pc.first_instance = scene.instances.size();
  for (size_t p = 0; p < parts.parts.size(); ++p) {
    Instance in;
    in.name = name + "/" + parts.parts[p].name;
    in.sub_scene = static_cast<uint32_t>(scene.sub_scenes.size());
    scene.sub_scenes.push_back(std::move(parts.parts[p]));
    scene.instances.push_back(in);
  }
  if (!parts.skins.empty()) {
    SubScene sub{name + "/skin", {}, {}};
    for (const SkinnedMesh& skin : parts.skins) {
      MeshObject o;
      o.name = skin.name;
      o.mesh = skin.bind;  // UVs and triangles; apply() writes positions and normals
      o.triangle_material = skin.triangle_material;
      sub.meshes.push_back(std::move(o));
    }
    pc.skin_sub_scene = static_cast<int>(scene.sub_scenes.size());
    pc.skin_instance = scene.instances.size();
    Instance in;
    in.name = sub.name;
    in.sub_scene = static_cast<uint32_t>(scene.sub_scenes.size());
    scene.sub_scenes.push_back(std::move(sub));
    scene.instances.push_back(in);
    deforming.push_back(static_cast<uint32_t>(pc.skin_sub_scene));
    pc.skins = std::move(parts.skins);
  }
  characters.push_back(std::move(pc));
  apply(start_time);
  const double seconds = cycle_seconds(characters.back().character);
  if (seconds > 0.0 && start_time == 0.0 && end_time < seconds) {
    end_time = seconds;
    frame_count = std::max(frame_count, static_cast<int>(std::ceil(seconds * kCharacterFps)) + 1);
  }
}

AnimatedScene load_animated_scene(const std::string& path, const LoadOptions& options, Skinning skinning) {
  AnimatedScene a;
  a.scene.strict = options.strict;
  const std::string ext = lower_extension(path);
  if (ext == ".aff") {
    a.aff = std::make_unique<AffScene>(load_aff(path));
    a.scene = std::move(a.aff->scene);
    a.aff->scene = Scene{};
    a.start_time = a.aff->start_time;
    a.end_time = a.aff->end_time;
    a.frame_count = a.aff->frame_count;
    for (const AffAnimatedTriangles& tpa : a.aff->animated_triangles) a.deforming.push_back(tpa.sub_scene);
    a.apply(a.start_time);
    return a;
  }
  // 3DS files carry keyframer tracks only sometimes: animated ones are characters.
  const bool animated_3ds = ext == ".3ds" && assimp_import::read(path, false).scene->mNumAnimations > 0;
  if (ext == ".ms3d" || ext == ".glb" || ext == ".gltf" || animated_3ds) {
    a.scene.source = path;
    a.add_character(std::filesystem::path(path).stem().string(), path, glm::mat4(1.0f), "", -1, false, skinning);
    // Frame the character as it stands at time 0, lit from above and in front.
    Bounds3 bounds;
    for (const Instance& in : a.scene.instances)
      for (const MeshObject& m : a.scene.sub_scenes[in.sub_scene].meshes)
        bounds.extend(transform_bounds(m.mesh.bounds(), in.world_from_object * m.world_from_object));
    if (bounds.empty()) throw InputError(path, "the character has no triangles to draw");
    frame_model(a.scene, bounds, model_axes(path), options.view);
    return a;
  }
  if (ext == ".json") {
    SceneFile file = load_scene_json_full(path, options.strict);
    a.scene = std::move(file.scene);
    for (const CharacterSpec& c : file.characters) {
      try {
        a.add_character(c.name, c.model, c.world_from_object, c.clip, c.clip_index, c.cycle, skinning);
      } catch (const Error& e) {
        throw InputError(c.file, c.line, std::string("character '") + c.name + "': " + e.what());
      }
    }
    return a;
  }
  a.scene = load_scene(path, options);
  return a;
}

}  // namespace zrak
