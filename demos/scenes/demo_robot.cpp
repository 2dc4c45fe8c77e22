// The thesis's third demo: an animated character. RobotExpressive (glTF, 14 clips) with smooth
// (linear blend) skins, or cut into rigid parts with --skinning rigid (AnimatedScene::add_character), its materials made reflective (kr 0.3), scaled
// to 3 m tall on a tiled floor, ringed by pillars and teapots, with glass balls (instances
// of one sphere sub-scene) orbiting it; ~40K triangles. DemoInput::clip switches the clip,
// cycle_clips plays them all in turn. Any MS3D/glTF character can stand in for the robot
// (make_demo("robot", model)); it is scaled to the same height.
#include <algorithm>
#include <cmath>

#include <glm/gtc/constants.hpp>

#include "demos/common/demo.h"
#include "demos/scenes/demo_scenes.h"
#include "demos/scenes/procedural.h"
#include "host/accel/instances.h"
#include "host/core/check.h"
#include "host/scene/mesh.h"

namespace zrak::demo {
namespace {

constexpr float kHeight = 3.0f;      // the character's height at time 0, in metres
constexpr int kBalls = 5;
constexpr float kOrbit = 2.6f, kBallRadius = 0.4f;
constexpr int kPillars = 8;
constexpr float kPillarRing = 7.0f;

// A column: a cylinder of `sides` facets and `rings` bands (smooth normals), caps included.
Mesh pillar(float radius, float height, int sides, int rings) {
  Mesh m;
  const float two_pi = glm::two_pi<float>();
  for (int j = 0; j <= rings; ++j)
    for (int k = 0; k <= sides; ++k) {
      const float a = two_pi * k / sides, y = height * j / rings;
      // Fluting: a slight ripple of the radius.
      const float r = radius * (1.0f + 0.04f * std::cos(a * 12.0f));
      m.positions.emplace_back(r * std::cos(a), y, -r * std::sin(a));
      m.uvs.emplace_back(float(k) / sides, float(j) / rings);
    }
  add_grid_triangles(m, rings, sides);
  // Caps: a fan around a centre vertex each.
  for (int cap = 0; cap < 2; ++cap) {
    const float y = cap ? height : 0.0f;
    const uint32_t centre = static_cast<uint32_t>(m.positions.size());
    m.positions.emplace_back(0.0f, y, 0.0f);
    m.uvs.emplace_back(0.5f, 0.5f);
    const uint32_t first = static_cast<uint32_t>(cap ? rings * (sides + 1) : 0);
    for (int k = 0; k < sides; ++k) {
      if (cap) m.triangles.emplace_back(centre, first + k, first + k + 1);
      else m.triangles.emplace_back(centre, first + k + 1, first + k);
    }
  }
  smooth_normals(m);
  return m;
}

class RobotDemo final : public Demo {
 public:
  RobotDemo(std::string model, Skinning skinning) : model_(std::move(model)), skinning_(skinning) {}

  std::string name() const override { return "robot"; }
  std::string description() const override {
    return "a reflective skeletal character with glass balls orbiting it; keys pick the clip";
  }

  AnimatedScene build() override {
    AnimatedScene a;
    Scene& s = a.scene;
    const std::string path =
        asset_path(model_.empty() ? "scenes/characters/robot-expressive/RobotExpressive.glb" : model_);
    s.source = "demo:robot:" + path;

    // The character, then scaled to kHeight with its feet on the floor and centred at the origin.
    const size_t first_material = s.materials.size();
    a.add_character("robot", path, glm::mat4(1.0f), "", -1, false, skinning_);
    PlacedCharacter& pc = a.characters.back();
    Bounds3 bounds;
    for (size_t p = 0; p < pc.part_node.size(); ++p) {
      const Instance& in = s.instances[pc.first_instance + p];
      for (const MeshObject& m : s.sub_scenes[in.sub_scene].meshes)
        bounds.extend(transform_bounds(m.mesh.bounds(), in.world_from_object * m.world_from_object));
    }
    if (pc.skin_sub_scene >= 0)  // smooth skinning: the skin, posed at time 0
      for (const MeshObject& m : s.sub_scenes[static_cast<size_t>(pc.skin_sub_scene)].meshes)
        bounds.extend(transform_bounds(m.mesh.bounds(), s.instances[pc.skin_instance].world_from_object));
    if (bounds.empty()) throw InputError(path, "the character has no triangles to draw");
    const float k = kHeight / std::max(bounds.extent().y, 1e-6f);
    pc.world_from_character = scale(k) * translate(Vec3(-bounds.center().x, -bounds.min.y, -bounds.center().z));
    character_ = a.characters.size() - 1;
    for (size_t i = first_material; i < s.materials.size(); ++i) {  // its own materials, made reflective
      Material& m = s.materials[i];
      m.kr = MaterialParam::value(0.3f);
      m.ks = MaterialParam::value(std::max(m.ks.constant.x, 0.5f));
      m.shininess = MaterialParam::value(std::max(m.shininess.constant.x, 60.0f));
    }
    if (first_material == s.materials.size()) {  // a character with no materials of its own
      Material m;
      m.name = "robot metal";
      m.kr = MaterialParam::value(0.3f);
      m.ks = MaterialParam::value(0.5f);
      const uint32_t id = add_material(s, m);
      for (size_t p = 0; p < pc.part_node.size(); ++p) s.instances[pc.first_instance + p].material = int(id);
      if (pc.skin_sub_scene >= 0) s.instances[pc.skin_instance].material = int(id);
    }

    // The floor: a checkered disc-ish square, slightly reflective.
    Material floor;
    floor.name = "floor";
    floor.color = MaterialParam::rgb(Vec3(1.0f));
    floor.color.texture = add_texture(s, procedural_texture("demo:robot/floor", 512, 512, 3, [](float u, float v) {
      const int i = int(std::floor(u * 16.0f)), j = int(std::floor(v * 16.0f));
      const float n = fbm(u * 60.0f, v * 60.0f, 3, 77u);
      const Vec3 c = ((i + j) & 1) ? Vec3(0.75f, 0.72f, 0.68f) : Vec3(0.18f, 0.2f, 0.24f);
      const float fu = std::fabs(std::fmod(u * 16.0f, 1.0f) - 0.5f), fv = std::fabs(std::fmod(v * 16.0f, 1.0f) - 0.5f);
      const float grout = std::max(fu, fv) > 0.47f ? 0.5f : 1.0f;
      return c * grout * (0.85f + 0.3f * n);
    }));
    floor.ks = MaterialParam::value(0.3f);
    floor.kr = MaterialParam::value(0.15f);
    s.meshes.push_back(mesh_object("floor", heightfield(40, 24.0f, [](float, float) { return 0.0f; }), add_material(s, floor)));

    // Pillars around it, a teapot on a plinth beside every third.
    Material marble;
    marble.name = "marble";
    marble.color = MaterialParam::rgb(Vec3(1.0f));
    marble.color.texture = add_texture(s, procedural_texture("demo:robot/marble", 128, 256, 3, [](float u, float v) {
      const float vein = std::sin(20.0f * u + 8.0f * fbm(4.0f * u, 4.0f * v, 4, 13u) + 6.0f * v);
      return glm::mix(Vec3(0.92f, 0.9f, 0.86f), Vec3(0.45f, 0.42f, 0.4f), std::pow(std::fabs(vein), 8.0f));
    }));
    marble.ks = MaterialParam::value(0.4f);
    marble.shininess = MaterialParam::value(40.0f);
    const uint32_t marble_m = add_material(s, marble);
    Material brass;
    brass.name = "brass";
    brass.color = MaterialParam::rgb(Vec3(0.8f, 0.6f, 0.25f));
    brass.kd = MaterialParam::value(0.6f);
    brass.ks = MaterialParam::value(0.6f);
    brass.shininess = MaterialParam::value(50.0f);
    brass.kr = MaterialParam::value(0.35f);
    brass.gloss = MaterialParam::value(0.05f);
    const uint32_t brass_m = add_material(s, brass);
    const Mesh column = pillar(0.45f, 5.0f, 40, 24);  // 2,000 triangles
    const Mesh teapot = load_mesh(asset_path("tests/data/teapot/teapot.obj"));
    const Bounds3 tb = teapot.bounds();
    const float tscale = 0.9f / tb.extent().y;
    for (int i = 0; i < kPillars; ++i) {
      const float ang = glm::two_pi<float>() * (i + 0.5f) / kPillars;
      const Vec3 at(kPillarRing * std::cos(ang), 0.0f, kPillarRing * std::sin(ang));
      s.meshes.push_back(mesh_object("pillar", column, marble_m, translate(at)));
      if (i % 3 == 0) {  // three teapots (6,320 triangles each)
        const float b = ang + glm::pi<float>() / kPillars;
        const Vec3 p(0.85f * kPillarRing * std::cos(b), 0.0f, 0.85f * kPillarRing * std::sin(b));
        s.meshes.push_back(mesh_object("plinth", box(Vec3(0.6f, 0.5f, 0.6f)), marble_m, translate(p + Vec3(0, 0.5f, 0))));
        s.meshes.push_back(mesh_object("teapot", teapot, brass_m,
                                       translate(p + Vec3(0, 1.0f, 0)) * rotate_y(-b) * scale(tscale) *
                                           translate(Vec3(-tb.center().x, -tb.min.y, -tb.center().z))));
      }
    }

    // Glass balls orbiting the character: one sphere sub-scene, kBalls instances.
    const uint32_t ball_sub = add_sphere_sub_scene(
        s, "ball", kBallRadius, add_material(s, glass_material(0.8f, Vec3(0.2f, 0.1f, 0.03f))));
    first_ball_ = s.instances.size();
    for (int i = 0; i < kBalls; ++i) add_instance(s, "ball_" + std::to_string(i), ball_sub);

    s.lights.push_back(panel_light("key", Vec3(1.0f, 0.97f, 0.92f), Vec3(4.0f, 9.0f, 6.0f), 2.0f));

    s.camera = look_at(Vec3(0.0f, 2.6f, 8.0f), Vec3(0.0f, 1.4f, 0.0f), 50.0f);
    s.settings.width = s.settings.height = 512;
    s.settings.max_depth = 3;
    s.settings.ambient = Vec3(0.12f);
    s.settings.background = Vec3(0.1f, 0.12f, 0.18f);
    clip_ = -1;
    update(0.0, DemoInput{}, a);
    return a;
  }

  void update(double t, const DemoInput& input, AnimatedScene& a) override {
    Character& c = a.characters.at(character_).character;
    if (!c.clips.empty()) {
      if (input.cycle_clips && !c.cycling()) {
        c.cycle_all();
      } else if (input.clip >= 0 && (input.clip != clip_ || c.cycling())) {
        c.play(static_cast<size_t>(input.clip) % c.clips.size());
      }
      if (input.clip >= 0) clip_ = input.clip;
    }
    a.apply(t);  // the character's pose at t
    for (int i = 0; i < kBalls; ++i) {
      const float ang = 0.7f * static_cast<float>(t) + glm::two_pi<float>() * i / kBalls;
      const float y = 1.2f + 0.8f * std::sin(1.3f * static_cast<float>(t) + 1.7f * i);
      a.scene.instances.at(first_ball_ + i).world_from_object =
          translate(Vec3(kOrbit * std::cos(ang), y, kOrbit * std::sin(ang)));
    }
  }

 private:
  std::string model_;
  Skinning skinning_ = kDefaultSkinning;
  size_t character_ = 0, first_ball_ = 0;
  int clip_ = -1;
};

}  // namespace

std::unique_ptr<Demo> make_robot_demo(const std::string& model, Skinning skinning) {
  return std::make_unique<RobotDemo>(model, skinning);
}

}  // namespace zrak::demo
