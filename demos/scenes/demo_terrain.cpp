// The thesis's first demo: primitives over a textured terrain. A 36×36-quad heightfield
// (smooth shared-vertex normals, a procedural RGB texture made from its own heights), the
// Utah teapot with glossy reflection, a helix tube whose reflectivity is a greyscale stripe
// map, and a refractive ball; ~10K triangles. One point light (with rectangle edges ready
// for the app's area-light key) that DemoInput::light_move moves; the helix turns and the
// ball bobs, both through instances; the camera is the app's free camera.
#include <cmath>

#include <glm/gtc/constants.hpp>

#include "demos/common/demo.h"
#include "demos/scenes/demo_scenes.h"
#include "demos/scenes/procedural.h"
#include "host/scene/mesh.h"

namespace zrak::demo {
namespace {

constexpr int kGrid = 36;          // quads per side: 2 · 36² = 2,592 triangles
constexpr float kTerrainSize = 24.0f;

// Gentle hills that rise towards the edges; a flat-ish valley in the middle where the objects stand.
float terrain_height(float x, float z) {
  const float r = std::sqrt(x * x + z * z);
  const float rim = glm::smoothstep(3.0f, 11.0f, r);
  const float hills = 3.2f * fbm(0.12f * x + 7.3f, 0.12f * z + 1.9f, 4, 11u);
  const float ripples = 0.25f * fbm(0.6f * x, 0.6f * z, 2, 5u);
  return rim * hills + ripples - 0.3f;
}

// RGB over the terrain's uv: grass in the valley, rock on the slopes, snow on the tops, with noise.
Vec3 terrain_colour(float u, float v) {
  const float x = (u - 0.5f) * kTerrainSize, z = (0.5f - v) * kTerrainSize;
  const float h = terrain_height(x, z);
  const float e = 0.05f;
  const float slope = std::hypot(terrain_height(x + e, z) - terrain_height(x - e, z),
                                 terrain_height(x, z + e) - terrain_height(x, z - e)) / (2.0f * e);
  const float n = fbm(3.0f * x, 3.0f * z, 3, 23u);
  const Vec3 grass = glm::mix(Vec3(0.10f, 0.30f, 0.06f), Vec3(0.30f, 0.45f, 0.12f), n);
  const Vec3 rock = glm::mix(Vec3(0.30f, 0.26f, 0.22f), Vec3(0.50f, 0.46f, 0.40f), n);
  const Vec3 snow(0.85f, 0.87f, 0.90f);
  Vec3 c = glm::mix(grass, rock, glm::smoothstep(0.35f, 0.8f, slope));
  c = glm::mix(c, snow, glm::smoothstep(2.0f, 2.6f, h + 0.4f * n));
  // A darker path through the valley.
  const float path = 1.0f - glm::smoothstep(0.25f, 0.6f, std::fabs(z - 1.2f * std::sin(0.35f * x)));
  return glm::mix(c, Vec3(0.36f, 0.28f, 0.18f) * (0.8f + 0.4f * n), 0.8f * path);
}

class TerrainDemo final : public Demo {
 public:
  std::string name() const override { return "terrain"; }
  std::string description() const override {
    return "textured terrain, a glossy teapot, a helix with a reflectivity map and a glass ball";
  }

  AnimatedScene build() override {
    AnimatedScene a;
    Scene& s = a.scene;
    s.source = "demo:terrain";

    // Terrain: static geometry.
    Material ground;
    ground.name = "terrain";
    ground.color = MaterialParam::rgb(Vec3(1.0f));
    ground.color.texture = add_texture(s, procedural_texture("demo:terrain/colour", 256, 256, 3, terrain_colour));
    ground.ks = MaterialParam::value(0.05f);
    ground.shininess = MaterialParam::value(16.0f);
    s.meshes.push_back(mesh_object("terrain", heightfield(kGrid, kTerrainSize, terrain_height), add_material(s, ground)));

    // The teapot, glossy copper, standing in the valley (static).
    Mesh teapot = load_mesh(asset_path("tests/data/teapot/teapot.obj"));
    const Bounds3 tb = teapot.bounds();
    const float teapot_scale = 1.4f / tb.extent().y;
    const Vec3 teapot_at(-2.2f, terrain_height(-2.2f, 0.8f), 0.8f);
    Material copper;
    copper.name = "glossy copper";
    copper.color = MaterialParam::rgb(Vec3(0.8f, 0.36f, 0.14f));
    copper.kd = MaterialParam::value(0.6f);
    copper.ks = MaterialParam::value(0.6f);
    copper.shininess = MaterialParam::value(80.0f);
    copper.kr = MaterialParam::value(0.35f);
    copper.gloss = MaterialParam::value(0.06f);  // radians
    s.meshes.push_back(mesh_object("teapot", std::move(teapot), add_material(s, copper),
                                   translate(teapot_at) * rotate_y(0.6f) * scale(teapot_scale) *
                                       translate(Vec3(-tb.center().x, -tb.min.y, -tb.center().z))));

    // The helix: a sub-scene that turns about its axis; kr from a stripe map along the tube.
    Material chrome;
    chrome.name = "striped chrome";
    chrome.color = MaterialParam::rgb(Vec3(0.85f, 0.80f, 0.55f));
    chrome.kd = MaterialParam::value(0.5f);
    chrome.ks = MaterialParam::value(0.8f);
    chrome.shininess = MaterialParam::value(60.0f);
    chrome.kr = MaterialParam::value(0.9f);
    chrome.kr.texture = add_texture(s, procedural_texture("demo:terrain/helix-kr", 64, 8, 1, [](float u, float) {
      const float stripe = glm::smoothstep(-0.15f, 0.15f, std::sin(glm::two_pi<float>() * 6.0f * u));
      return Vec3(0.05f + 0.95f * stripe);
    }));
    SubScene helix;
    helix.name = "helix";
    helix.meshes.push_back(mesh_object("helix", helix_tube(0.55f, 2.4f, 3.0f, 0.13f, 96, 8), add_material(s, chrome)));
    helix_ = add_instance(s, "helix", add_sub_scene(s, std::move(helix)));

    // The glass ball: one sphere in a sub-scene, bobbing above the valley floor.
    const uint32_t glass = add_material(s, glass_material(0.7f, Vec3(0.25f, 0.08f, 0.05f)));
    ball_ = add_instance(s, "ball", add_sphere_sub_scene(s, "ball", kBallRadius, glass));

    // One point light; as a rectangle (the app's key) it is a 2 × 2 panel facing down.
    s.lights.push_back(panel_light("sun", Vec3(1.0f, 0.97f, 0.9f), kLightStart, 2.0f));

    s.camera = look_at(Vec3(1.5f, 3.2f, 8.5f), Vec3(0.0f, 0.7f, 0.0f), 50.0f);
    s.settings.width = s.settings.height = 512;
    s.settings.max_depth = 3;
    s.settings.ambient = Vec3(0.12f);
    s.settings.background = Vec3(0.45f, 0.62f, 0.88f);
    light_offset_ = Vec3(0.0f);
    last_t_ = 0.0;
    update(0.0, DemoInput{}, a);
    return a;
  }

  void update(double t, const DemoInput& input, AnimatedScene& a) override {
    Scene& s = a.scene;
    // The light moves by what the input asks, integrated over the time since the last update.
    const double dt = t > last_t_ ? t - last_t_ : 0.0;
    last_t_ = t;
    light_offset_ += input.light_move * static_cast<float>(dt);
    if (!s.lights.empty()) s.lights[0].position = kLightStart + light_offset_;

    const Vec3 helix_at(2.4f, terrain_height(2.4f, -0.6f) - 0.1f, -0.6f);
    s.instances.at(helix_).world_from_object = translate(helix_at) * rotate_y(0.6f * static_cast<float>(t));
    const float bob = 0.25f * std::sin(1.6f * static_cast<float>(t));
    const Vec3 ball_at(0.2f, terrain_height(0.2f, 2.2f) + kBallRadius + 0.3f + bob, 2.2f);
    s.instances.at(ball_).world_from_object = translate(ball_at);
  }

 private:
  static constexpr float kBallRadius = 0.75f;
  inline static const Vec3 kLightStart{5.0f, 9.0f, 6.0f};
  size_t helix_ = 0, ball_ = 0;
  Vec3 light_offset_{0.0f};
  double last_t_ = 0.0;
};

}  // namespace

std::unique_ptr<Demo> make_terrain_demo() { return std::make_unique<TerrainDemo>(); }

}  // namespace zrak::demo
