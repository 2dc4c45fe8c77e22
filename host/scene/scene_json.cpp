// zrak's JSON scene format; docs/scene-format.md is the user's description of every key.
//
// A file is parsed by nlohmann-json, then walked once more as text (LineIndexer) to learn the
// line of every element, so that a bad value can be reported as "file:line: key.path: what".
// Includes are loaded depth first; materials and sub-scenes each form one namespace across all
// files and are read before anything refers to them: all files' materials, then all files'
// sub-scenes, then each file's lights and objects, then each file's instances and characters.
#include "host/scene/scene_json.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>
#include <unordered_map>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/log.h"
#include "host/scene/json_document.h"
#include "host/scene/model.h"
#include "host/scene/texture.h"
#include "host/core/image_size.h"

namespace zrak {
namespace {
namespace fs = std::filesystem;
using namespace json_doc;

const std::vector<std::string>& texture_wrap_names() {
  static const std::vector<std::string> names{"repeat", "clamp", "mirror"};
  return names;
}

// A sphere survives a transform only when it is a similarity (rotation, uniform scale, move).
bool is_similarity(const glm::mat4& m, float& scale) {
  const Vec3 c[3] = {Vec3(m[0]), Vec3(m[1]), Vec3(m[2])};
  scale = glm::length(c[0]);
  for (int i = 0; i < 3; ++i) {
    if (std::abs(glm::length(c[i]) - scale) > 1e-5f * scale) return false;
    for (int j = i + 1; j < 3; ++j)
      if (std::abs(glm::dot(c[i], c[j])) > 1e-5f * scale * scale) return false;
  }
  return scale > 0;
}

// --- The loader ----------------------------------------------------------------------------

// Where read_objects puts what it reads: the static scene or a sub-scene.
struct Target {
  std::vector<MeshObject>* meshes;
  std::vector<Sphere>* spheres;
};

class SceneLoader {
 public:
  SceneFile load(const std::string& path, bool strict) {
    scene_.source = path;
    load_file(path, {});
    // Strict when asked, or when any file of the scene says so (before any model is read).
    scene_.strict = strict;
    for (const auto& doc : docs_) {
      const Node r = root(*doc);
      if (!r.has("strict")) continue;
      if (!r["strict"].v->is_boolean()) r["strict"].fail("expected true or false, " + r["strict"].found());
      scene_.strict = scene_.strict || r["strict"].v->get<bool>();
    }
    read_camera_and_settings();
    for (const auto& doc : docs_) read_materials(root(*doc));
    for (const auto& doc : docs_) read_sub_scenes(root(*doc));
    for (const auto& doc : docs_) {
      const Node r = root(*doc);
      if (r.has("lights")) read_lights(r["lights"]);
      if (r.has("objects")) read_objects(r["objects"], glm::mat4(1.0f), "", static_target());
    }
    for (const auto& doc : docs_) {
      const Node r = root(*doc);
      if (r.has("instances")) read_instances(r["instances"]);
      if (r.has("characters")) read_characters(r["characters"]);
    }
    add_missing_tangents();
    SceneFile out;
    out.scene = std::move(scene_);
    out.characters = std::move(characters_);
    return out;
  }

 private:
  static Node root(const Document& doc) { return {&doc, &doc.root, ""}; }

  // A mesh with a normal-mapped material needs tangents: computed here when its file had none.
  void add_missing_tangents() {
    const auto fill = [&](std::vector<MeshObject>& meshes) {
      for (MeshObject& o : meshes) {
        if (!o.mesh.tangents.empty()) continue;
        const bool mapped = std::any_of(o.triangle_material.begin(), o.triangle_material.end(), [&](uint32_t m) {
          return m < scene_.materials.size() && scene_.materials[m].normal_map.texture >= 0;
        });
        if (!mapped) continue;
        if (o.mesh.uvs.empty()) {
          log_warn(scene_.source + ": object '" + o.name +
                   "' has a normal-mapped material but no texture coordinates: its normals are not mapped");
          continue;
        }
        compute_tangents(o.mesh);
      }
    };
    fill(scene_.meshes);
    for (SubScene& s : scene_.sub_scenes) fill(s.meshes);
  }

  std::string resolve(const Node& n, const std::string& file) const {
    const fs::path p(file);
    return (p.is_absolute() ? p : n.doc->dir / p).lexically_normal().string();
  }
  // A file a scene element names; missing, the message names both.
  std::string existing_file(const Node& n, const std::string& what) const {
    const std::string file = n.string();
    const std::string path = resolve(n, file);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
      n.fail(what + " '" + file + "' not found (looked for " + path + ")");
    return path;
  }

  // Includes first (depth first, in order), then the file itself; a file reached twice is
  // read once, a file reached from itself is a cycle.
  void load_file(const std::string& path, std::vector<std::string> chain) {
    std::error_code ec;
    const std::string canonical = fs::weakly_canonical(path, ec).string();
    auto doc = parse_document(path);
    const Node r = root(*doc);
    r.expect_object({"include", "strict", "camera", "settings", "lights", "materials", "objects", "sub_scenes",
                     "instances", "characters"});
    chain.push_back(canonical);
    chain_names_.push_back(path);
    loaded_.insert(canonical);
    if (r.has("include")) {
      const Node list = r["include"];
      list.expect_array();
      for (size_t i = 0; i < list.v->size(); ++i) {
        const Node inc = list.item(i);
        const std::string file = existing_file(inc, "included file");
        const std::string file_canonical = fs::weakly_canonical(file, ec).string();
        const auto cycle = std::find(chain.begin(), chain.end(), file_canonical);
        if (cycle != chain.end()) {
          std::string names;
          for (size_t k = static_cast<size_t>(cycle - chain.begin()); k < chain.size(); ++k)
            names += chain_names_[k] + " → ";
          inc.fail("include cycle: " + names + file);
        }
        if (!loaded_.count(file_canonical)) load_file(file, chain);
      }
    }
    chain_names_.pop_back();
    docs_.push_back(std::move(doc));
  }

  // The top file's camera and settings; where it has none, the first included file's that
  // has. Every file's are checked, used or not.
  void read_camera_and_settings() {
    const Document* top = docs_.back().get();
    bool have_camera = false, have_settings = false;
    for (const auto& doc : docs_) {
      const Node r = root(*doc);
      if (r.has("camera")) {
        Camera camera;
        read_camera(r["camera"], camera);
        if (doc.get() == top || (!have_camera && !top->root.contains("camera"))) scene_.camera = camera;
        have_camera = true;
      }
      if (r.has("settings")) {
        RenderSettings settings;
        read_settings(r["settings"], settings);
        if (doc.get() == top || (!have_settings && !top->root.contains("settings"))) scene_.settings = settings;
        have_settings = true;
      }
    }
  }

  static void read_settings(const Node& s, RenderSettings& out) {
    s.expect_object({"size", "spp", "depth", "area_samples", "glossy_samples", "tile", "ambient",
                     "background", "sky", "seed", "min_weight", "shadows"});
    if (s.has("size")) {
      const Node size = s["size"];
      if (!size.v->is_array() || size.v->size() != 2)
        size.fail("expected [width, height], " + size.found());
      out.width = static_cast<int>(size.item(0).integer(1, kMaxImageSide));
      out.height = static_cast<int>(size.item(1).integer(1, kMaxImageSide));
    }
    if (s.has("spp")) out.samples_per_pixel = static_cast<int>(s["spp"].integer(1, limits::kMaxSpp));
    if (s.has("depth")) out.max_depth = static_cast<int>(s["depth"].integer(0, limits::kMaxDepth));
    if (s.has("area_samples")) out.area_light_samples = static_cast<int>(s["area_samples"].integer(1, limits::kMaxAreaSamples));
    if (s.has("glossy_samples")) out.glossy_samples = static_cast<int>(s["glossy_samples"].integer(1, limits::kMaxGlossySamples));
    if (s.has("tile")) out.tile_size = static_cast<int>(s["tile"].integer(limits::kMinTile, limits::kMaxTile));
    if (s.has("ambient")) out.ambient = s["ambient"].rgb();
    if (s.has("background")) out.background = s["background"].rgb();
    if (s.has("sky")) {
      const Node sky = s["sky"];
      sky.expect_object({"zenith", "up"});
      out.sky = true;
      out.sky_zenith = sky.require("zenith").rgb();
      if (sky.has("up")) {
        const Vec3 up = sky["up"].vec3();
        if (!(glm::length(up) > 0.0f)) sky["up"].fail("the sky's up direction must not be [0, 0, 0]");
        out.sky_up = glm::normalize(up);
      }
    }
    if (s.has("seed")) out.seed = static_cast<uint32_t>(s["seed"].integer(0, 4294967295LL));
    if (s.has("shadows")) {
      const std::string mode = s["shadows"].string();
      if (mode == "filtered") out.shadows = ShadowMode::kFiltered;
      else if (mode == "opaque") out.shadows = ShadowMode::kOpaque;
      else s["shadows"].fail(unknown_name("shadow mode", mode, {"filtered", "opaque"}));
    }
    if (s.has("min_weight")) {
      out.min_weight = s["min_weight"].number_min(0.0f);
      if (out.min_weight >= 1.0f) s["min_weight"].fail("must be < 1 (every ray would stop at once)");
    }
  }

  static void read_camera(const Node& c, Camera& cam) {
    c.expect_object({"position", "look_at", "up", "orientation", "fov", "projection_distance", "window"});
    c.exclusive("look_at", "orientation");
    c.exclusive("fov", "projection_distance");
    if (c.has("position")) cam.position = c["position"].vec3();
    if (c.has("up") && !c.has("look_at"))
      c["up"].fail("'up' goes with 'look_at' (an 'orientation' sets the up direction itself)");
    if (c.has("look_at")) {
      const Vec3 d = c["look_at"].vec3() - cam.position;
      if (!(glm::length(d) > 0)) c["look_at"].fail("the camera looks at its own position");
      cam.forward = glm::normalize(d);
      const Vec3 up = c.has("up") ? c["up"].direction() : Vec3(0, 1, 0);
      const Vec3 right = glm::cross(cam.forward, up);
      if (!(glm::length(right) > 1e-6f))
        (c.has("up") ? c["up"] : c["look_at"]).fail("the up direction is parallel to the viewing direction");
      cam.up = glm::normalize(glm::cross(glm::normalize(right), cam.forward));
    } else if (c.has("orientation")) {
      const glm::quat q = c["orientation"].quaternion();
      cam.forward = glm::normalize(q * Vec3(0, 0, -1));
      cam.up = glm::normalize(q * Vec3(0, 1, 0));
    }
    if (c.has("fov")) {
      cam.fov_y_degrees = c["fov"].number_min(0.0f, false);
      if (cam.fov_y_degrees >= 180.0f) c["fov"].fail("a vertical field of view must be < 180 degrees");
    }
    if (c.has("projection_distance") || c.has("window")) {
      const float distance = c.require("projection_distance").number_min(0.0f, false);
      const Node window = c.require("window");
      const Vec2 w = window.vec2();
      if (!(w.x > 0 && w.y > 0)) window.fail("the window's width and height must be > 0");
      cam.fov_y_degrees = glm::degrees(2.0f * std::atan(w.y / 2.0f / distance));
    }
  }

  // --- Materials ---

  TextureWrap wrap_mode(const Node& n) const {
    const std::string name = n.string();
    const auto& names = texture_wrap_names();
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) n.fail(unknown_name("wrap mode", name, names));
    return static_cast<TextureWrap>(it - names.begin());
  }

  // A constant (number, or RGB for colour parameters) or a texture times a constant. `check`
  // rejects a bad constant; `to_internal` converts the file's unit (degrees for gloss).
  MaterialParam param(const Node& n, bool rgb, const std::function<void(const Node&, const Vec3&)>& check,
                      float to_internal = 1.0f, bool data = false) {
    const auto constant = [&](const Node& c) {
      const Vec3 value = rgb ? (c.v->is_number() ? Vec3(c.number()) : c.vec3()) : Vec3(c.number());
      check(c, value);
      return value * to_internal;
    };
    if (!n.v->is_object()) return MaterialParam::rgb(constant(n));
    n.expect_object({"texture", "value", "scale", "offset", "rotation", "wrap"});
    MaterialParam p = MaterialParam::rgb(n.has("value") ? constant(n["value"]) : Vec3(to_internal));
    const Node tex = n.require("texture");
    const std::string file = existing_file(tex, "texture file");
    const TextureWrap wrap = n.has("wrap") ? wrap_mode(n["wrap"]) : TextureWrap::kRepeat;
    try {
      p.texture = add_texture(scene_, file, rgb ? 3 : 1, wrap, data);
    } catch (const InputError& e) {
      tex.fail(e.what());
    }
    if (n.has("scale")) p.uv_scale = n["scale"].vec2();
    if (n.has("offset")) p.uv_offset = n["offset"].vec2();
    if (n.has("rotation")) p.uv_rotation = glm::radians(n["rotation"].number());
    return p;
  }

  void read_materials(const Node& r) {
    if (!r.has("materials")) return;
    const Node list = r["materials"];
    if (!list.v->is_object()) list.fail("expected an object of named materials { \"name\": { … } }, " + list.found());
    for (const auto& [name, value] : list.v->items()) {
      const Node m = list[name];
      if (material_file_.count(name))
        m.fail("material '" + name + "' is already defined in " + material_file_[name]);
      m.expect_object({"color", "kd", "ks", "shininess", "kr", "gloss", "kt", "ior", "absorption", "emission",
                       "occlusion", "normal_map", "alpha", "alpha_mode", "alpha_cutoff"});
      Material mat;
      mat.name = name;
      const auto at_least_0 = [](const Node& c, const Vec3& v) {
        if (v.x < 0 || v.y < 0 || v.z < 0) c.fail("must be >= 0, found " + c.v->dump());
      };
      if (m.has("color")) mat.color = param(m["color"], true, at_least_0);
      if (m.has("kd")) mat.kd = param(m["kd"], false, at_least_0);
      if (m.has("ks")) mat.ks = param(m["ks"], false, at_least_0);
      if (m.has("shininess")) mat.shininess = param(m["shininess"], false, at_least_0);
      if (m.has("kr")) mat.kr = param(m["kr"], false, at_least_0);
      if (m.has("kt")) mat.kt = param(m["kt"], false, at_least_0);
      if (m.has("absorption")) mat.absorption = param(m["absorption"], true, at_least_0);
      if (m.has("emission")) mat.emission = param(m["emission"], true, at_least_0);
      if (m.has("occlusion")) mat.occlusion = param(m["occlusion"], false, at_least_0);
      if (m.has("normal_map")) {
        const Node nm = m["normal_map"];
        if (!nm.v->is_object() || !nm.has("texture"))
          nm.fail("a normal map is a texture: { \"texture\": \"FILE\", \"value\": scale, … }, " + nm.found());
        // Its texels are directions, read as stored (not sRGB-decoded); value: glTF's scale.
        mat.normal_map = param(nm, true, [](const Node&, const Vec3&) {}, 1.0f, /*data=*/true);
      }
      if (m.has("alpha")) mat.alpha = param(m["alpha"], false, at_least_0);
      if (m.has("alpha_mode")) {
        const std::string mode = m["alpha_mode"].string();
        if (mode == "opaque") mat.alpha_mode = AlphaMode::kOpaque;
        else if (mode == "mask") mat.alpha_mode = AlphaMode::kMask;
        else if (mode == "blend") mat.alpha_mode = AlphaMode::kBlend;
        else m["alpha_mode"].fail(unknown_name("alpha mode", mode, {"opaque", "mask", "blend"}));
      }
      if (m.has("alpha_cutoff")) mat.alpha_cutoff = m["alpha_cutoff"].number_min(0.0f);
      if (m.has("gloss"))
        mat.gloss = param(m["gloss"], false, [](const Node& c, const Vec3& v) {
          if (!(v.x >= 0 && v.x < 90)) c.fail("a gloss angle is in degrees, 0 <= angle < 90; found " + c.v->dump());
        }, glm::radians(1.0f));
      if (m.has("ior")) {
        mat.ior = param(m["ior"], false, [](const Node& c, const Vec3& v) {
          if (!(v.x > 0)) c.fail("the index of refraction must be > 0, found " + c.v->dump());
        });
        if (mat.ior.texture >= 0) {
          const auto& texels = scene_.textures[static_cast<size_t>(mat.ior.texture)].texels;
          if (std::any_of(texels.begin(), texels.end(), [](float t) { return !(t > 0); }))
            m["ior"]["texture"].fail("the index of refraction must be > 0, but this texture has texels of 0");
        }
      }
      if (name == "default") {
        scene_.materials[0] = mat;
        material_index_[name] = 0;
      } else {
        material_index_[name] = static_cast<uint32_t>(scene_.materials.size());
        scene_.materials.push_back(mat);
      }
      material_file_[name] = m.doc->path;
    }
  }

  uint32_t material(const Node& n) const {
    const std::string name = n.string();
    const auto it = material_index_.find(name);
    if (it != material_index_.end()) return it->second;
    std::vector<std::string> known;
    for (const auto& [k, index] : material_index_) known.push_back(k);
    std::sort(known.begin(), known.end());
    n.fail(unknown_name("material", name, known));
  }

  // --- Lights ---

  void read_lights(const Node& list) {
    list.expect_array();
    static const std::vector<std::string> types{"point", "rectangle", "sphere", "disk"};
    for (size_t i = 0; i < list.v->size(); ++i) {
      const Node l = list.item(i);
      if (!l.v->is_object()) l.fail("expected an object { … }, " + l.found());
      const Node type = l.require("type");
      const std::string t = type.string();
      const auto it = std::find(types.begin(), types.end(), t);
      if (it == types.end()) type.fail(unknown_name("light type", t, types));
      Light light;
      light.type = static_cast<LightType>(it - types.begin());
      std::vector<std::string> keys{"type", "name", "color", "intensity"};
      const std::vector<std::vector<std::string>> extra{
          {"position"},
          {"position", "corner", "edge_u", "edge_v", "samples"},
          {"position", "radius", "samples"},
          {"position", "radius", "normal", "samples"}};
      keys.insert(keys.end(), extra[static_cast<size_t>(light.type)].begin(), extra[static_cast<size_t>(light.type)].end());
      l.expect_object(keys);
      if (l.has("name")) light.name = l["name"].string();
      light.color = l.has("color") ? l["color"].rgb() : Vec3(1.0f);
      if (l.has("intensity")) light.color *= l["intensity"].number_min(0.0f);
      // Without its own count an area light follows settings.area_light_samples (0), so
      // the renderer's --area-samples still reaches it.
      light.samples = l.has("samples") ? static_cast<int>(l["samples"].integer(1, 4096))
                      : light.type == LightType::kPoint ? 1 : 0;
      if (light.type == LightType::kRectangle) {
        light.edge_u = l.require("edge_u").vec3();
        light.edge_v = l.require("edge_v").vec3();
        const float area = glm::length(glm::cross(light.edge_u, light.edge_v));
        if (!(area > 1e-6f * glm::length(light.edge_u) * glm::length(light.edge_v)) || !(area > 0))
          l.fail("edge_u and edge_v must be non-zero and not parallel (the rectangle has no area)");
        l.exclusive("corner", "position");
        if (!l.has("corner") && !l.has("position")) l.fail("missing key 'corner' (or 'position', its centre)");
        light.position = l.has("corner") ? l["corner"].vec3() + 0.5f * (light.edge_u + light.edge_v)
                                         : l["position"].vec3();
      } else {
        light.position = l.require("position").vec3();
      }
      if (light.type == LightType::kSphere || light.type == LightType::kDisk)
        light.radius = l.require("radius").number_min(0.0f, false);
      if (light.type == LightType::kDisk) light.normal = l.require("normal").direction();
      scene_.lights.push_back(light);
    }
  }

  // --- Objects ---

  // "transform": {translate, rotate, scale} (applied scale, then rotate, then translate) or
  // "matrix": 4 rows of 4 numbers; identity when neither.
  glm::mat4 local_transform(const Node& o) const {
    o.exclusive("transform", "matrix");
    glm::mat4 m(1.0f);
    if (o.has("matrix")) {
      const Node rows = o["matrix"];
      if (!rows.v->is_array() || rows.v->size() != 4) rows.fail("expected 4 rows of 4 numbers, " + rows.found());
      for (size_t r = 0; r < 4; ++r) {
        const auto row = rows.item(r).numbers(4);
        for (int c = 0; c < 4; ++c) m[c][static_cast<int>(r)] = row[static_cast<size_t>(c)];
      }
      if (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1)
        rows.item(3).fail("the last row must be [0, 0, 0, 1] (an affine transform)");
      if (!(std::abs(glm::determinant(glm::mat3(m))) > 0)) rows.fail("the matrix is singular");
      return m;
    }
    if (!o.has("transform")) return m;
    const Node t = o["transform"];
    t.expect_object({"translate", "rotate", "scale"});
    if (t.has("translate")) m = glm::translate(m, t["translate"].vec3());
    if (t.has("rotate")) {
      const Node r = t["rotate"];
      if (r.v->is_object() && r.has("quaternion")) {
        r.expect_object({"quaternion"});
        m = m * glm::mat4_cast(r["quaternion"].quaternion());
      } else {
        r.expect_object({"axis", "angle", "quaternion"});
        m = glm::rotate(m, glm::radians(r.require("angle").number()), r.require("axis").direction());
      }
    }
    if (t.has("scale")) {
      const Node s = t["scale"];
      const Vec3 k = s.v->is_number() ? Vec3(s.number()) : s.vec3();
      if (k.x == 0 || k.y == 0 || k.z == 0) s.fail("a scale must not be 0");
      m = glm::scale(m, k);
    }
    return m;
  }

  Target static_target() { return {&scene_.meshes, &scene_.spheres}; }

  void read_objects(const Node& list, const glm::mat4& parent, const std::string& group,
                    const Target& target) {
    list.expect_array();
    for (size_t i = 0; i < list.v->size(); ++i) {
      const Node o = list.item(i);
      if (!o.v->is_object()) o.fail("expected an object { … }, " + o.found());
      const int kinds = o.has("mesh") + o.has("sphere") + o.has("objects");
      if (kinds != 1)
        o.fail(kinds ? "an object is one of 'mesh', 'sphere' or 'objects' (a group), not several"
                     : "an object needs 'mesh', 'sphere' or 'objects' (a group)");
      std::string own_group = group;
      if (o.has("group")) {
        const std::string name = o["group"].string();
        if (name.empty()) o["group"].fail("a group name must not be empty");
        own_group = group.empty() ? name : group + "/" + name;
      }
      if (o.has("objects")) {
        o.expect_object({"group", "objects", "transform", "matrix"});
        read_objects(o["objects"], parent * local_transform(o), own_group, target);
      } else if (o.has("mesh")) {
        o.expect_object({"mesh", "name", "group", "transform", "matrix", "material"});
        read_mesh(o, parent * local_transform(o), own_group, target);
      } else {
        o.expect_object({"sphere", "name", "group", "transform", "matrix", "material"});
        read_sphere(o, parent * local_transform(o), own_group, target);
      }
    }
  }

  void read_mesh(const Node& o, const glm::mat4& world_from_local, const std::string& group,
                 const Target& target) {
    const Node file = o["mesh"];
    const std::string path = existing_file(file, "model file");
    const uint32_t override_material = o.has("material") ? material(o["material"]) : 0;
    const size_t materials_before = scene_.materials.size(), textures_before = scene_.textures.size();
    MeshObject obj;
    try {
      obj = load_model(path, scene_);
    } catch (const InputError& e) {
      file.fail(e.what());
    }
    if (o.has("material")) {
      // The model's own materials and their textures are unused: nothing else refers to them.
      scene_.materials.resize(materials_before);
      scene_.textures.resize(textures_before);
    }
    if (o.has("name")) obj.name = o["name"].string();
    if (obj.name.empty()) obj.name = fs::path(path).stem().string();
    obj.group = group;
    obj.world_from_object = world_from_local * obj.world_from_object;
    if (o.has("material")) obj.triangle_material.assign(obj.mesh.triangle_count(), override_material);
    target.meshes->push_back(std::move(obj));
  }

  void read_sphere(const Node& o, const glm::mat4& world_from_local, const std::string& group,
                   const Target& target) {
    const Node s = o["sphere"];
    s.expect_object({"center", "radius"});
    Sphere sphere;
    sphere.center = s.has("center") ? s["center"].vec3() : Vec3(0.0f);
    sphere.radius = s.require("radius").number_min(0.0f, false);
    float scale = 1.0f;
    if (!is_similarity(world_from_local, scale))
      o.fail("a sphere can only be moved, rotated and scaled uniformly; its transform (with its groups') is not");
    sphere.center = Vec3(world_from_local * Vec4(sphere.center, 1.0f));
    sphere.radius *= scale;
    if (!is_finite(sphere.center) || !std::isfinite(sphere.radius))
      o.fail("the transformed sphere is out of float range");
    if (!within_coordinate_limit(sphere.center + Vec3(sphere.radius)) ||
        !within_coordinate_limit(sphere.center - Vec3(sphere.radius)))
      o.fail("the transformed sphere reaches beyond ±1e18 (zrak's limit on coordinates: |x| <= 1e18)");
    if (o.has("name")) sphere.name = o["name"].string();
    sphere.group = group;
    if (o.has("material")) sphere.material = material(o["material"]);
    target.spheres->push_back(sphere);
  }

  // --- Moving content ---

  static long line_of(const Node& n) {
    const auto it = n.doc->lines.find(n.path);
    return it == n.doc->lines.end() ? 0 : it->second;
  }
  static std::string where(const Node& n) {
    const long line = line_of(n);
    return n.doc->path + (line > 0 ? ":" + std::to_string(line) : "");
  }

  // An instance's or character's placement: `transform` or `matrix` as for objects, and
  // usable for moving rays into its space: every element finite, invertible, the inverse finite.
  glm::mat4 placement(const Node& o) const {
    const glm::mat4 m = local_transform(o);
    const Node& at = o.has("matrix") ? o["matrix"] : o.has("transform") ? o["transform"] : o;
    bool finite = true;
    for (int c = 0; c < 4; ++c) finite = finite && is_finite(Vec3(m[c])) && std::isfinite(m[c][3]);
    if (!finite) at.fail("the transform is out of float range");
    const double det = glm::determinant(glm::dmat3(glm::mat3(m)));
    if (!(std::abs(det) > 0) || !std::isfinite(det)) at.fail("the transform is singular (it flattens space)");
    const glm::mat4 inverse = glm::inverse(m);
    for (int c = 0; c < 4; ++c)
      if (!is_finite(Vec3(inverse[c])))
        at.fail("the transform is too close to singular: its inverse is out of float range");
    return m;
  }

  void read_sub_scenes(const Node& r) {
    if (!r.has("sub_scenes")) return;
    const Node list = r["sub_scenes"];
    if (!list.v->is_object())
      list.fail("expected an object of named sub-scenes { \"name\": { \"objects\": [ … ] } }, " + list.found());
    // In the order they are written (nlohmann keeps keys sorted).
    std::vector<std::string> names;
    for (const auto& [name, value] : list.v->items()) names.push_back(name);
    std::stable_sort(names.begin(), names.end(), [&](const std::string& x, const std::string& y) {
      return line_of(list[x]) < line_of(list[y]);
    });
    for (const std::string& name : names) {
      const Node s = list[name];
      if (name.empty()) s.fail("a sub-scene name must not be empty");
      const auto known = sub_scene_index_.find(name);
      if (known != sub_scene_index_.end())
        s.fail("sub-scene '" + name + "' is already defined at " + sub_scene_where_[known->second]);
      s.expect_object({"objects"});
      SubScene sub;
      sub.name = name;
      read_objects(s.require("objects"), glm::mat4(1.0f), "", {&sub.meshes, &sub.spheres});
      if (sub.meshes.empty() && sub.spheres.empty())
        s.fail("sub-scene '" + name + "' is empty: it needs at least one mesh or sphere");
      sub_scene_index_[name] = static_cast<uint32_t>(scene_.sub_scenes.size());
      sub_scene_where_.push_back(where(s));
      scene_.sub_scenes.push_back(std::move(sub));
    }
  }

  uint32_t sub_scene(const Node& n) const {
    const std::string name = n.string();
    const auto it = sub_scene_index_.find(name);
    if (it != sub_scene_index_.end()) return it->second;
    std::vector<std::string> known;
    for (const auto& [k, index] : sub_scene_index_) known.push_back(k);
    std::sort(known.begin(), known.end());
    if (known.empty()) n.fail("unknown sub-scene '" + name + "': the scene defines no \"sub_scenes\"");
    n.fail(unknown_name("sub-scene", name, known));
  }

  // A name unique among `taken` (name → where it was given).
  static void claim_name(const Node& n, const std::string& name, const std::string& kind,
                         std::unordered_map<std::string, std::string>& taken) {
    const auto it = taken.find(name);
    if (it != taken.end()) n.fail(kind + " name '" + name + "' is already used at " + it->second);
    taken[name] = where(n);
  }

  void read_instances(const Node& list) {
    list.expect_array();
    for (size_t i = 0; i < list.v->size(); ++i) {
      const Node o = list.item(i);
      o.expect_object({"name", "sub_scene", "transform", "matrix", "material"});
      Instance inst;
      inst.sub_scene = sub_scene(o.require("sub_scene"));
      inst.world_from_object = placement(o);
      if (o.has("material")) inst.material = static_cast<int>(material(o["material"]));
      const std::string& sub_name = scene_.sub_scenes[inst.sub_scene].name;
      if (o.has("name")) {
        inst.name = o["name"].string();
        if (inst.name.empty()) o["name"].fail("an instance name must not be empty");
      } else {
        // "<sub-scene>#k", the first k not taken.
        for (int k = 0;; ++k) {
          inst.name = sub_name + "#" + std::to_string(k);
          if (!instance_names_.count(inst.name)) break;
        }
      }
      claim_name(o.has("name") ? o["name"] : o, inst.name, "instance", instance_names_);
      scene_.instances.push_back(std::move(inst));
    }
  }

  void read_characters(const Node& list) {
    list.expect_array();
    for (size_t i = 0; i < list.v->size(); ++i) {
      const Node o = list.item(i);
      o.expect_object({"name", "model", "transform", "matrix", "clip", "cycle"});
      CharacterSpec c;
      c.model = existing_file(o.require("model"), "character model file");
      c.world_from_object = placement(o);
      if (o.has("clip")) {
        const Node clip = o["clip"];
        if (clip.v->is_string()) {
          c.clip = clip.string();
          if (c.clip.empty()) clip.fail("a clip name must not be empty");
        } else if (clip.v->is_number_integer()) {
          c.clip_index = static_cast<int>(clip.integer(0, 1 << 30));
        } else {
          clip.fail("expected a clip name (string) or index (whole number >= 0), " + clip.found());
        }
      }
      if (o.has("cycle")) {
        const Node cycle = o["cycle"];
        if (!cycle.v->is_boolean()) cycle.fail("expected true or false, " + cycle.found());
        c.cycle = cycle.v->get<bool>();
      }
      c.name = o.has("name") ? o["name"].string() : fs::path(c.model).stem().string();
      if (c.name.empty()) (o.has("name") ? o["name"] : o).fail("a character name must not be empty");
      claim_name(o.has("name") ? o["name"] : o, c.name, "character", character_names_);
      c.file = o.doc->path;
      c.line = line_of(o);
      characters_.push_back(std::move(c));
    }
  }

  Scene scene_;
  std::vector<std::unique_ptr<Document>> docs_;  // includes before their includer; top file last
  std::set<std::string> loaded_;
  std::vector<std::string> chain_names_;
  std::unordered_map<std::string, uint32_t> material_index_{{"default", 0}};
  std::unordered_map<std::string, std::string> material_file_;
  std::unordered_map<std::string, uint32_t> sub_scene_index_;
  std::vector<std::string> sub_scene_where_;  // per sub-scene: "file:line"
  std::unordered_map<std::string, std::string> instance_names_, character_names_;  // → "file:line"
  std::vector<CharacterSpec> characters_;
};

}  // namespace

Scene load_scene_json(const std::string& path, bool strict) { return SceneLoader().load(path, strict).scene; }

SceneFile load_scene_json_full(const std::string& path, bool strict) { return SceneLoader().load(path, strict); }

}  // namespace zrak
