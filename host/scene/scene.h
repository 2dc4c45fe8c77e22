// What a scene is on the host: camera, lights, materials (docs/architecture.md, "Shading
// model"), textures, meshes, spheres and render settings. Loaders fill it (scene_json.h,
// obj_convention.h, model.h); the renderer flattens it for the device (host/device/flatten.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "host/core/math.h"
#include "host/scene/mesh.h"

namespace zrak {

// --- Textures ------------------------------------------------------------------------------

enum class TextureWrap { kRepeat, kClamp, kMirror };

// A bitmap in linear float, rows top to bottom; 1 channel (greyscale) or 3 (RGB).
// One level of a texture's mip chain below level 0 (host/scene/texture.h, build_mip_levels).
struct TextureLevel {
  int width = 0, height = 0;
  std::vector<float> texels;  // width * height * channels, rows top to bottom
};

struct Texture {
  std::string path;
  int width = 0, height = 0, channels = 0;
  std::vector<float> texels;  // width * height * channels (level 0)
  TextureWrap wrap = TextureWrap::kRepeat;
  // Levels 1, 2, … down to 1×1 (build_mip_levels; make_texture builds them). Empty: the
  // texture has level 0 only and is never minified. Stale once `texels` change: rebuild.
  std::vector<TextureLevel> mips;
  bool data = false;  // an 8-bit file's values as stored (normal maps, …), not sRGB-decoded
};

// --- Materials -----------------------------------------------------------------------------

// One material parameter: `constant`, times the texture sampled at uv · uv_scale + uv_offset
// when there is one (as OBJ's Kd × map_Kd). RGB parameters use all of `constant`; scalar
// ones its x (a greyscale texture scales it; an RGB texture's mean does).
struct MaterialParam {
  Vec3 constant{0.0f};
  int texture = -1;  // index into Scene::textures; -1: none
  Vec2 uv_scale{1.0f}, uv_offset{0.0f};
  float uv_rotation = 0.0f;  // radians (glTF's KHR_texture_transform); 0 everywhere else

  static MaterialParam value(float v) { return {Vec3(v), -1, Vec2(1.0f), Vec2(0.0f), 0.0f}; }
  static MaterialParam rgb(const Vec3& c) { return {c, -1, Vec2(1.0f), Vec2(0.0f), 0.0f}; }
};

// How a material's alpha decides coverage (glTF's alphaMode).
enum class AlphaMode { kOpaque, kMask, kBlend };

// The Phong/Whitted material (docs/architecture.md, "Shading model"). Defaults: a matte light
// grey.
struct Material {
  std::string name;
  MaterialParam color = MaterialParam::rgb(Vec3(0.8f));  // C, RGB
  MaterialParam kd = MaterialParam::value(1.0f);         // diffuse coefficient
  MaterialParam ks = MaterialParam::value(0.0f);         // specular coefficient
  MaterialParam shininess = MaterialParam::value(32.0f); // Phong exponent n
  MaterialParam kr = MaterialParam::value(0.0f);         // mirror/glossy reflection weight
  MaterialParam gloss = MaterialParam::value(0.0f);      // glossy cone half-angle, radians (0 = mirror)
  MaterialParam kt = MaterialParam::value(0.0f);         // transmission weight
  MaterialParam ior = MaterialParam::value(1.0f);        // index of refraction η (> 0)
  MaterialParam absorption = MaterialParam::rgb(Vec3(0.0f));  // σ per unit length, RGB
  MaterialParam emission = MaterialParam::rgb(Vec3(0.0f));    // light given off, RGB
  MaterialParam occlusion = MaterialParam::value(1.0f);       // scales the ambient term
  MaterialParam normal_map = MaterialParam::value(1.0f);      // tangent-space map; constant.x = scale
  MaterialParam alpha = MaterialParam::value(1.0f);           // coverage
  AlphaMode alpha_mode = AlphaMode::kOpaque;
  float alpha_cutoff = 0.5f;  // kMask: alpha below this is no surface
};

// --- Geometry ------------------------------------------------------------------------------

// A triangle mesh placed in the world (or, in a SubScene, in the sub-scene's space).
// Triangles keep object space; the renderer bakes world_from_object into them.
struct MeshObject {
  std::string name;   // from the scene file or the model's part name
  std::string group;  // named group it belongs to ("" for none)
  Mesh mesh;
  glm::mat4 world_from_object{1.0f};
  std::vector<uint32_t> triangle_material;  // per triangle: index into Scene::materials
};

struct Sphere {
  std::string name, group;
  Vec3 center{0.0f};
  float radius = 1.0f;  // > 0
  uint32_t material = 0;
};

// A sub-scene's box from the thesis's OBJ convention (`…BBox` objects); used by moving content.
struct SubSceneBox {
  std::string name;
  Bounds3 bounds;
};

// --- Lights and camera ---------------------------------------------------------------------

enum class LightType { kPoint, kRectangle, kSphere, kDisk };

struct Light {
  std::string name;
  LightType type = LightType::kPoint;
  Vec3 color{1.0f};        // emitted RGB (intensity for a point light)
  Vec3 position{0.0f};     // point; centre of the rectangle, sphere or disk
  Vec3 edge_u{0.0f}, edge_v{0.0f};  // rectangle: full edge vectors from one corner to the next
  Vec3 normal{0.0f, -1.0f, 0.0f};   // disk: the side it lights
  float radius = 0.0f;     // sphere, disk
  int samples = 1;         // shadow rays per shading point: 1 for a point light; 0 for an
                           // area light means RenderSettings::area_light_samples
};

struct Camera {
  Vec3 position{0.0f, 0.0f, 5.0f};
  Vec3 forward{0.0f, 0.0f, -1.0f};  // unit
  Vec3 up{0.0f, 1.0f, 0.0f};        // unit, orthogonal to forward
  float fov_y_degrees = 45.0f;      // vertical field of view
};

// A camera looking along `forward` at the centre of `bounds`, far enough back that their
// bounding sphere fills the vertical field of view.
Camera camera_framing(const Bounds3& bounds, const Vec3& forward = Vec3(0.0f, 0.0f, -1.0f),
                      float fov_y_degrees = 45.0f);

// The limits of RenderSettings, the one place the scene format (docs/scene-format.md) and
// the command line take them from.
namespace limits {
constexpr int kMaxSpp = 65536;
constexpr int kMaxDepth = 64;
constexpr int kMaxAreaSamples = 4096;
constexpr int kMaxGlossySamples = 4096;
constexpr int kMinTile = 8, kMaxTile = 1024;
}  // namespace limits

// What a transmitting surface (kt > 0) does to shadow rays: lets light through, times kt and
// its medium's absorption (filtered, as Tachyon and POV-Ray), or blocks it (opaque, the thesis).
enum class ShadowMode { kOpaque, kFiltered };

struct RenderSettings {
  int width = 640, height = 480;
  int samples_per_pixel = 1;
  int max_depth = 5;             // reflection/refraction bounces
  int area_light_samples = 16;   // default shadow rays per area light (a light may override)
  int glossy_samples = 8;        // rays in a glossy cone
  int tile_size = 64;            // 8 … 1024
  float min_weight = 1e-3f;      // a ray whose weight falls below this stops
  Vec3 ambient{0.05f};
  Vec3 background{0.0f};         // what a ray that hits nothing sees (the sky's horizon)
  bool sky = false;              // a gradient from `background` at the horizon to sky_zenith
  Vec3 sky_zenith{0.0f};
  Vec3 sky_up{0.0f, 1.0f, 0.0f}; // unit
  uint32_t seed = 0;
  int first_sample = 0;          // progressive rendering: this frame draws samples first_sample …
  bool jitter = false;           // jitter even one sample per pixel (always with more than one)
  ShadowMode shadows = ShadowMode::kFiltered;
};

// --- Moving content (docs/architecture.md, "Moving content") ---------------------------

// Geometry in a space of its own, built into its own kd-tree once; instances place it.
// Its meshes' world_from_object place them in the sub-scene's space (baked at build).
struct SubScene {
  std::string name;
  std::vector<MeshObject> meshes;
  std::vector<Sphere> spheres;
};

// A sub-scene placed in the world. Many instances may share one sub-scene.
struct Instance {
  std::string name;
  uint32_t sub_scene = 0;             // index into Scene::sub_scenes
  glm::mat4 world_from_object{1.0f};  // affine; non-uniform scale allowed
  int material = -1;                  // index into Scene::materials overriding every
                                      // primitive's own; -1: the primitives' materials
};

struct Scene {
  std::string source;  // the file it came from
  std::string default_view;  // a bare model's chosen camera as scene-file JSON (default_view.h); "" otherwise
  bool strict = false;  // a texture a model names that is missing or unreadable is an error, not a warning
  Camera camera;
  RenderSettings settings;
  std::vector<Light> lights;
  std::vector<Material> materials;  // materials[0] is the default material
  std::vector<Texture> textures;
  // The static geometry, in world space: one sub-scene under an identity instance.
  std::vector<MeshObject> meshes;
  std::vector<Sphere> spheres;
  std::vector<SubSceneBox> sub_scene_boxes;
  // Moving content: sub-scenes and the instances that place them (whoever animates the
  // scene rewrites the instances' transforms every frame).
  std::vector<SubScene> sub_scenes;
  std::vector<Instance> instances;

  Scene() { materials.push_back(Material{"default"}); }
};

}  // namespace zrak
