// The JSON scene format (docs/scene-format.md): every element parses into the values worked
// out by hand here, and every kind of bad input is an InputError naming file, line and key.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/core/check.h"
#include "host/core/image_io.h"
#include "host/scene/scene_json.h"
#include "tests/support/gltf_quad.h"
#include "tests/support/input_error.h"
#include "tests/support/temp_dir.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using zrak::Scene;
using zrak::Vec3;
using zrak::test::input_error;
using zrak::test::TempDir;

namespace {

std::string write(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.file(name);
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The error of loading `text` as a scene file named scene.json.
std::string scene_error(const std::string& text) {
  TempDir dir;
  const std::string path = write(dir, "scene.json", text);
  return input_error([&] { zrak::load_scene_json(path); });
}

Scene load_text(const TempDir& dir, const std::string& text) {
  return zrak::load_scene_json(write(dir, "scene.json", text));
}

void check_vec(const Vec3& got, const Vec3& want, double eps = 1e-5) {
  INFO("got (" << got.x << ", " << got.y << ", " << got.z << "), want (" << want.x << ", " << want.y
               << ", " << want.z << ")");
  CHECK(got.x == Approx(want.x).margin(eps));
  CHECK(got.y == Approx(want.y).margin(eps));
  CHECK(got.z == Approx(want.z).margin(eps));
}

// A single triangle with UVs, in object space.
const char* kTriangleObj =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";

}  // namespace

TEST_CASE("scene json: an empty scene has zrak's defaults", "[scene]") {
  TempDir dir;
  const Scene s = load_text(dir, "{}");
  CHECK(s.source == dir.file("scene.json"));
  check_vec(s.camera.forward, {0, 0, -1});
  check_vec(s.camera.up, {0, 1, 0});
  CHECK(s.camera.fov_y_degrees == 45.0f);
  CHECK(s.materials.size() == 1);
  CHECK(s.lights.empty());
  CHECK(s.spheres.empty());
  CHECK(s.meshes.empty());
}

TEST_CASE("scene json: camera by look-at, quaternion and projection distance", "[scene]") {
  TempDir dir;
  SECTION("look_at with a default up") {
    const Scene s = load_text(dir, R"({"camera": {"position": [1, 2, 3], "look_at": [1, 2, -7], "fov": 60}})");
    check_vec(s.camera.position, {1, 2, 3});
    check_vec(s.camera.forward, {0, 0, -1});
    check_vec(s.camera.up, {0, 1, 0});
    CHECK(s.camera.fov_y_degrees == Approx(60.0));
  }
  SECTION("look_at with an up that is not orthogonal: up is made orthogonal") {
    // forward (0, 0, -1); up (0, 1, 1) loses its component along forward: (0, 1, 0).
    const Scene s = load_text(dir, R"({"camera": {"position": [0, 0, 0], "look_at": [0, 0, -2], "up": [0, 1, 1]}})");
    check_vec(s.camera.forward, {0, 0, -1});
    check_vec(s.camera.up, {0, 1, 0});
  }
  SECTION("look_at along a diagonal") {
    // from (0,0,0) to (1,1,0): forward (1,1,0)/√2; up (0,1,0) minus its part along forward,
    // (0,1,0) - ½(1,1,0) = (-½, ½, 0), normalised (-1, 1, 0)/√2.
    const Scene s = load_text(dir, R"({"camera": {"position": [0, 0, 0], "look_at": [1, 1, 0]}})");
    const float h = 1.0f / std::sqrt(2.0f);
    check_vec(s.camera.forward, {h, h, 0});
    check_vec(s.camera.up, {-h, h, 0});
  }
  SECTION("orientation as [w, x, y, z]: 90 degrees about +y turns -z into -x") {
    const float c = std::cos(glm::radians(45.0f));
    const Scene s = load_text(dir, R"({"camera": {"orientation": [)" + std::to_string(c) + ", 0, " +
                                       std::to_string(c) + ", 0]}}");
    check_vec(s.camera.forward, {-1, 0, 0});
    check_vec(s.camera.up, {0, 1, 0});
  }
  SECTION("orientation as {w, x, y, z}, not unit length: normalised") {
    // 180 degrees about +x (w = 0, x = 2 before normalising): forward +z, up -y.
    const Scene s = load_text(dir, R"({"camera": {"orientation": {"w": 0, "x": 2, "y": 0, "z": 0}}})");
    check_vec(s.camera.forward, {0, 0, 1});
    check_vec(s.camera.up, {0, -1, 0});
  }
  SECTION("projection distance and window: fov_y = 2 atan(h / 2 / d)") {
    const Scene a = load_text(dir, R"({"camera": {"projection_distance": 1, "window": [2, 2]}})");
    CHECK(a.camera.fov_y_degrees == Approx(90.0));
    const Scene b = load_text(dir, R"({"camera": {"projection_distance": 1.2, "window": [1.6, 1.2]}})");
    CHECK(b.camera.fov_y_degrees == Approx(2.0 * std::atan(0.5) * 180.0 / M_PI));
  }
}

TEST_CASE("scene json: settings", "[scene]") {
  TempDir dir;
  const Scene s = load_text(dir, R"({"settings": {"size": [320, 200], "spp": 4, "depth": 7,
      "area_samples": 9, "glossy_samples": 5, "tile": 16, "ambient": 0.25,
      "background": [0.1, 0.2, 0.3], "seed": 4000000000, "min_weight": 0.01}})");
  const auto& r = s.settings;
  CHECK(r.width == 320);
  CHECK(r.height == 200);
  CHECK(r.samples_per_pixel == 4);
  CHECK(r.max_depth == 7);
  CHECK(r.area_light_samples == 9);
  CHECK(r.glossy_samples == 5);
  CHECK(r.tile_size == 16);
  check_vec(r.ambient, Vec3(0.25f));
  check_vec(r.background, {0.1f, 0.2f, 0.3f});
  CHECK(r.seed == 4000000000u);
  CHECK(r.min_weight == Approx(0.01));
}

TEST_CASE("scene json: lights of every type", "[scene]") {
  TempDir dir;
  const Scene s = load_text(dir, R"({
    "settings": {"area_samples": 12},
    "lights": [
      {"type": "point", "name": "key", "position": [1, 2, 3], "color": [1, 0.5, 0.25], "intensity": 4},
      {"type": "rectangle", "corner": [-1, 5, -1], "edge_u": [2, 0, 0], "edge_v": [0, 0, 2]},
      {"type": "rectangle", "position": [0, 5, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "samples": 3},
      {"type": "sphere", "position": [0, 3, 0], "radius": 0.5, "color": 2},
      {"type": "disk", "position": [0, 4, 0], "radius": 0.25, "normal": [0, -2, 0], "samples": 7}
    ]})");
  REQUIRE(s.lights.size() == 5);
  const auto& p = s.lights[0];
  CHECK(p.type == zrak::LightType::kPoint);
  CHECK(p.name == "key");
  check_vec(p.position, {1, 2, 3});
  check_vec(p.color, {4, 2, 1});
  CHECK(p.samples == 1);
  const auto& r = s.lights[1];
  CHECK(r.type == zrak::LightType::kRectangle);
  check_vec(r.position, {0, 5, 0});  // corner + (edge_u + edge_v) / 2
  check_vec(r.edge_u, {2, 0, 0});
  check_vec(r.edge_v, {0, 0, 2});
  check_vec(r.color, Vec3(1));
  CHECK(r.samples == 0);  // 0: follows the settings' area_samples (12 here) when rendered
  check_vec(s.lights[2].position, {0, 5, 0});
  CHECK(s.lights[2].samples == 3);
  const auto& sp = s.lights[3];
  CHECK(sp.type == zrak::LightType::kSphere);
  CHECK(sp.radius == 0.5f);
  check_vec(sp.color, Vec3(2));
  const auto& d = s.lights[4];
  CHECK(d.type == zrak::LightType::kDisk);
  CHECK(d.radius == 0.25f);
  check_vec(d.normal, {0, -1, 0});
  CHECK(d.samples == 7);
}

TEST_CASE("scene json: material constants", "[scene]") {
  TempDir dir;
  const Scene s = load_text(dir, R"({"materials": {
      "glass": {"color": [0.9, 0.95, 1], "kd": 0.1, "ks": 0.5, "shininess": 200, "kr": 0.1,
                "gloss": 30, "kt": 0.85, "ior": 1.5, "absorption": [0.1, 0.2, 0.3]},
      "grey": {"color": 0.5},
      "default": {"color": [1, 0, 0]}}})");
  REQUIRE(s.materials.size() == 3);  // "default" replaces materials[0]
  check_vec(s.materials[0].color.constant, {1, 0, 0});
  const auto find = [&](const std::string& name) {
    for (const auto& m : s.materials)
      if (m.name == name) return m;
    FAIL("no material " << name);
    return zrak::Material{};
  };
  const zrak::Material g = find("glass");
  check_vec(g.color.constant, {0.9f, 0.95f, 1.0f});
  CHECK(g.color.texture == -1);
  CHECK(g.kd.constant.x == Approx(0.1));
  CHECK(g.ks.constant.x == Approx(0.5));
  CHECK(g.shininess.constant.x == Approx(200));
  CHECK(g.kr.constant.x == Approx(0.1));
  CHECK(g.gloss.constant.x == Approx(M_PI / 6));  // 30 degrees in the file, radians in Material
  CHECK(g.kt.constant.x == Approx(0.85));
  CHECK(g.ior.constant.x == Approx(1.5));
  check_vec(g.absorption.constant, {0.1f, 0.2f, 0.3f});
  check_vec(find("grey").color.constant, Vec3(0.5f));
  CHECK(find("grey").ks.constant.x == 0.0f);  // unset parameters keep Material's defaults
}

TEST_CASE("scene json: material parameters from textures", "[scene]") {
  TempDir dir;
  fs::create_directories(dir.path() / "tex");
  zrak::write_image(dir.file("tex/checker.png"), 2, 2, std::vector<float>(12, 1.0f));
  // The scene sits in a subdirectory: texture paths are relative to the scene file.
  const std::string path = write(dir, "scenes/scene.json", R"({"materials": {
      "a": {"color": {"texture": "../tex/checker.png", "scale": [2, 3], "offset": [0.5, 0.25],
                      "value": [0.5, 1, 1], "wrap": "clamp"},
            "kr": {"texture": "../tex/checker.png", "value": 0.5},
            "gloss": {"texture": "../tex/checker.png", "value": 10, "wrap": "mirror"}},
      "b": {"color": {"texture": "../tex/checker.png", "scale": [2, 3], "offset": [0.5, 0.25],
                      "value": [0.5, 1, 1], "wrap": "clamp"}}}})");
  const Scene s = zrak::load_scene_json(path);
  REQUIRE(s.materials.size() == 3);
  const zrak::Material& a = s.materials[1];
  REQUIRE(a.color.texture >= 0);
  const zrak::Texture& rgb = s.textures[static_cast<size_t>(a.color.texture)];
  CHECK(rgb.channels == 3);
  CHECK(rgb.wrap == zrak::TextureWrap::kClamp);
  CHECK(rgb.width == 2);
  CHECK(a.color.uv_scale == zrak::Vec2(2, 3));
  CHECK(a.color.uv_offset == zrak::Vec2(0.5f, 0.25f));
  check_vec(a.color.constant, {0.5f, 1, 1});
  REQUIRE(a.kr.texture >= 0);
  CHECK(s.textures[static_cast<size_t>(a.kr.texture)].channels == 1);  // scalar: greyscale
  CHECK(a.kr.constant.x == 0.5f);
  CHECK(a.kr.uv_scale == zrak::Vec2(1, 1));
  REQUIRE(a.gloss.texture >= 0);
  CHECK(s.textures[static_cast<size_t>(a.gloss.texture)].wrap == zrak::TextureWrap::kMirror);
  CHECK(a.gloss.constant.x == Approx(M_PI / 18));  // value in degrees
  CHECK(s.materials[2].color.texture == a.color.texture);  // same file and use: loaded once
  CHECK(s.textures.size() == 3);  // RGB clamp, grey repeat, grey mirror
}

TEST_CASE("scene json: emission, occlusion, a normal map read as data, texture rotation, tangents for it", "[scene]") {
  TempDir dir;
  const std::vector<uint8_t> px = {200, 100, 50, 255};
  std::ofstream(dir.file("n.png"), std::ios::binary) << zrak::test::png_rgba(1, 1, px);
  write(dir, "tri.obj", kTriangleObj);
  const Scene s = load_text(dir, R"({"materials": {
      "glow": {"emission": [1, 0.5, 0.25], "occlusion": 0.5,
               "normal_map": {"texture": "n.png", "value": 0.8},
               "color": {"texture": "n.png", "rotation": 90}}},
      "objects": [{"mesh": "tri.obj", "material": "glow"}]})");
  REQUIRE(s.materials.size() == 2);
  const zrak::Material& m = s.materials[1];
  check_vec(m.emission.constant, {1, 0.5f, 0.25f});
  CHECK(m.occlusion.constant.x == 0.5f);
  CHECK(m.normal_map.constant.x == Approx(0.8f));
  REQUIRE(m.normal_map.texture >= 0);
  const zrak::Texture& n = s.textures[static_cast<size_t>(m.normal_map.texture)];
  CHECK(n.data);
  check_vec(Vec3(n.texels[0], n.texels[1], n.texels[2]), {200 / 255.0f, 100 / 255.0f, 50 / 255.0f}, 1e-6);
  REQUIRE(m.color.texture >= 0);
  CHECK(m.color.texture != m.normal_map.texture);  // the same file as a colour: sRGB-decoded
  CHECK(s.textures[static_cast<size_t>(m.color.texture)].texels[0] == Approx(zrak::srgb_to_linear(200 / 255.0f)));
  CHECK(m.color.uv_rotation == Approx(M_PI / 2));
  // The OBJ triangle has no tangents of its own: computed at load, +u = +x.
  REQUIRE(s.meshes.size() == 1);
  REQUIRE(s.meshes[0].mesh.tangents.size() == s.meshes[0].mesh.positions.size());
  for (const zrak::Vec4& t : s.meshes[0].mesh.tangents) {
    CHECK(t.x == Approx(1.0f));
    CHECK(t.w == 1.0f);
  }
  CHECK_THAT(scene_error(R"({"materials": {"m": {"normal_map": 1}}})"), Contains("a normal map is a texture"));
}

TEST_CASE("scene json: spheres, transforms and groups compose", "[scene]") {
  TempDir dir;
  const Scene s = load_text(dir, R"({
    "materials": {"red": {"color": [1, 0, 0]}},
    "objects": [
      {"sphere": {"center": [1, 0, 0], "radius": 1}, "name": "trs", "material": "red",
       "transform": {"translate": [0, 0, 5], "rotate": {"axis": [0, 1, 0], "angle": 90}, "scale": 2}},
      {"sphere": {"radius": 0.5}, "matrix": [[1, 0, 0, 7], [0, 1, 0, 8], [0, 0, 1, 9], [0, 0, 0, 1]]},
      {"group": "car", "transform": {"translate": [10, 0, 0], "scale": 3}, "objects": [
        {"sphere": {"center": [0, 1, 0], "radius": 1}, "name": "body"},
        {"group": "wheel", "transform": {"translate": [1, 0, 0]}, "objects": [
          {"sphere": {"radius": 0.5}, "transform": {"rotate": {"quaternion": [0, 0, 0, 1]}, "translate": [0, 0, 1]}}
        ]}
      ]},
      {"sphere": {"radius": 1}, "group": "loose"},
      {"transform": {"translate": [0, -1, 0]}, "objects": [{"sphere": {"radius": 1}}]}
    ]})");
  REQUIRE(s.spheres.size() == 6);
  // T·R·S applied to (1, 0, 0): scale → (2, 0, 0); +90° about y → (0, 0, -2); move → (0, 0, 3).
  const auto& trs = s.spheres[0];
  CHECK(trs.name == "trs");
  check_vec(trs.center, {0, 0, 3});
  CHECK(trs.radius == Approx(2));
  CHECK(s.materials[trs.material].name == "red");
  check_vec(s.spheres[1].center, {7, 8, 9});  // row-major matrix: translation in the last column
  CHECK(s.spheres[1].material == 0);
  // Group (translate 10, scale 3) × object: (0, 1, 0) → (10, 3, 0), radius 3.
  CHECK(s.spheres[2].group == "car");
  check_vec(s.spheres[2].center, {10, 3, 0});
  CHECK(s.spheres[2].radius == Approx(3));
  // car × wheel × object: (0,0,0) → translate (0,0,1) after a 180° turn about z → wheel +x 1 →
  // car: 3·(1, 0, 1) + (10, 0, 0) = (13, 0, 3); radius 0.5·3.
  CHECK(s.spheres[3].group == "car/wheel");
  check_vec(s.spheres[3].center, {13, 0, 3});
  CHECK(s.spheres[3].radius == Approx(1.5));
  CHECK(s.spheres[4].group == "loose");
  CHECK(s.spheres[5].group.empty());  // a group entry without a name only moves its objects
  check_vec(s.spheres[5].center, {0, -1, 0});
}

TEST_CASE("scene json: mesh objects with transform, group and material override", "[scene]") {
  TempDir dir;
  write(dir, "models/tri.obj", kTriangleObj);
  const Scene s = load_text(dir, R"({
    "materials": {"gold": {"color": [1, 0.8, 0.3], "ks": 0.6}},
    "objects": [
      {"mesh": "models/tri.obj"},
      {"group": "g", "transform": {"translate": [0, 1, 0]}, "objects": [
        {"mesh": "models/tri.obj", "name": "moved", "material": "gold",
         "transform": {"translate": [5, 0, 0], "scale": [1, 2, 3]}}]},
      {"mesh": ")" + std::string(ZRAK_TEST_DATA_DIR) + R"(/teapot/teapot.obj"}
    ]})");
  REQUIRE(s.meshes.size() == 3);
  const auto& plain = s.meshes[0];
  CHECK(plain.name == "tri");
  CHECK(plain.group.empty());
  CHECK(plain.mesh.triangle_count() == 1);
  CHECK(plain.world_from_object == glm::mat4(1.0f));
  const auto& moved = s.meshes[1];
  CHECK(moved.name == "moved");
  CHECK(moved.group == "g");
  REQUIRE(moved.triangle_material.size() == 1);
  CHECK(s.materials[moved.triangle_material[0]].name == "gold");
  // (1, 1, 1) → scale (1, 2, 3) → +(5, 0, 0) → group +(0, 1, 0) = (6, 3, 3).
  check_vec(Vec3(moved.world_from_object * zrak::Vec4(1, 1, 1, 1)), {6, 3, 3});
  // The model files' own materials: tri.obj's (used by the first object) and teapot.obj's;
  // the overridden second object's are dropped.
  const auto from_model = [&](const std::string& file) {
    return std::count_if(s.materials.begin(), s.materials.end(),
                         [&](const zrak::Material& m) { return m.name.rfind(file + ":", 0) == 0; });
  };
  CHECK(from_model("tri.obj") == 1);
  CHECK(s.materials.size() == 1 + 1 + 1 + static_cast<size_t>(from_model("teapot.obj")));
  CHECK(s.meshes[2].name == "teapot");
  CHECK(s.meshes[2].mesh.triangle_count() > 1000);
}

TEST_CASE("scene json: includes merge, relative to the including file", "[scene]") {
  TempDir dir;
  write(dir, "lib/shared.json", R"({
    "camera": {"position": [0, 0, 9], "fov": 30},
    "settings": {"spp": 3},
    "lights": [{"type": "point", "position": [0, 10, 0]}],
    "materials": {"steel": {"ks": 0.9}},
    "objects": [{"sphere": {"radius": 1}, "name": "from-include"}]})");
  write(dir, "lib/more.json", R"({"include": ["shared.json"],
    "lights": [{"type": "point", "position": [1, 10, 0]}]})");
  SECTION("materials of an include are usable; its objects and lights come first") {
    const Scene s = load_text(dir, R"({"include": ["lib/shared.json", "lib/more.json"],
      "lights": [{"type": "point", "position": [2, 10, 0]}],
      "objects": [{"sphere": {"radius": 2}, "name": "own", "material": "steel"}]})");
    // shared.json is reached twice (directly and through more.json) and read once.
    REQUIRE(s.lights.size() == 3);
    CHECK(s.lights[0].position.x == 0);
    CHECK(s.lights[1].position.x == 1);
    CHECK(s.lights[2].position.x == 2);
    REQUIRE(s.spheres.size() == 2);
    CHECK(s.spheres[0].name == "from-include");
    CHECK(s.spheres[1].name == "own");
    CHECK(s.materials[s.spheres[1].material].name == "steel");
    // The top file has no camera or settings: the include's are used.
    CHECK(s.camera.fov_y_degrees == Approx(30));
    CHECK(s.settings.samples_per_pixel == 3);
  }
  SECTION("the including file's camera and settings win") {
    const Scene s = load_text(dir, R"({"include": ["lib/shared.json"], "camera": {"fov": 50},
      "settings": {"depth": 2}})");
    CHECK(s.camera.fov_y_degrees == Approx(50));
    check_vec(s.camera.position, {0, 0, 5});  // the top camera whole, not merged with the include's
    CHECK(s.settings.max_depth == 2);
    CHECK(s.settings.samples_per_pixel == 1);
  }
  SECTION("a cycle is an error naming the chain") {
    write(dir, "a.json", R"({"include": ["b.json"]})");
    write(dir, "b.json", "{\n  \"include\": [\"a.json\"]\n}");
    const std::string e = input_error([&] { zrak::load_scene_json(dir.file("a.json")); });
    CHECK_THAT(e, Contains("b.json:2: include[0]: include cycle: "));
    CHECK_THAT(e, Contains("a.json → " + dir.file("b.json") + " → " + dir.file("a.json")));
  }
  SECTION("a file including itself") {
    const std::string e = scene_error(R"({"include": ["scene.json"]})");
    CHECK_THAT(e, Contains("include cycle"));
  }
  SECTION("a missing include") {
    const std::string e = scene_error(R"({"include": ["nowhere.json"]})");
    CHECK_THAT(e, Contains("include[0]: included file 'nowhere.json' not found"));
  }
  SECTION("an error inside an include names the included file") {
    write(dir, "bad.json", "{\"lights\": [{\"type\": \"spot\"}]}");
    const std::string e = input_error([&] { load_text(dir, R"({"include": ["bad.json"]})"); });
    CHECK_THAT(e, Contains(dir.file("bad.json") + ":1: lights[0].type: unknown light type 'spot'"));
  }
  SECTION("a material defined in two files") {
    const std::string e = input_error([&] {
      load_text(dir, R"({"include": ["lib/shared.json"], "materials": {"steel": {}}})");
    });
    CHECK_THAT(e, Contains("materials.steel: material 'steel' is already defined in"));
    CHECK_THAT(e, Contains("shared.json"));
  }
}

TEST_CASE("scene json: malformed JSON gives line and column", "[scene]") {
  // Line 3 is `    "fov": 45,,`: the second comma, where a key should be, is column 15.
  const std::string e = scene_error("{\n  \"camera\": {\n    \"fov\": 45,,\n    \"position\": [0, 0, 1]\n  }\n}\n");
  CHECK_THAT(e, Contains("scene.json:3: column 15: malformed JSON"));
  // A file that ends early: line 2 is `  "lights": [`, 13 characters; the end is column 14.
  CHECK_THAT(scene_error("{\n  \"lights\": ["), Contains("scene.json:2: column 14: malformed JSON"));
  CHECK_THAT(scene_error("[1, 2]"), Contains("one JSON object"));
  CHECK_THAT(scene_error("{\"a\": 1, \"a\": 2}"), Contains("scene.json:1: a: duplicate key 'a'"));
  // Nesting a million levels deep is an error, not a stack overflow.
  const std::string deep = "{\"objects\": " + std::string(1000000, '[') + std::string(1000000, ']') + "}";
  CHECK_THAT(scene_error(deep), Contains("nested deeper than 256 levels"));
}

TEST_CASE("scene json: comments and a byte-order mark are accepted — lines still count", "[scene]") {
  TempDir dir;
  const Scene s = load_text(dir, "\xEF\xBB\xBF// a scene\n{ /* the camera\n */ \"camera\": {\"fov\": 30}}");
  CHECK(s.camera.fov_y_degrees == Approx(30));
  CHECK_THAT(scene_error("/* one\n two */\n{\"lights\": [ // three\n  {\"type\": \"spot\"}]}"),
             Contains("scene.json:4: lights[0].type: unknown light type 'spot'"));
  CHECK_THAT(scene_error(R"({"camera": {"up": [0, 1, 0]}})"), Contains("camera.up: 'up' goes with 'look_at'"));
}

TEST_CASE("scene json: an unknown key is named with its path and the nearest known key", "[scene]") {
  const std::string e = scene_error(
      "{\"objects\": [\n  {\"sphere\": {\"radius\": 1}},\n  {\"sphere\": {\"center\": [0, 0, 0],\n"
      "    \"raduis\": 2}}]}");
  CHECK_THAT(e, Contains("scene.json:4: objects[1].sphere.raduis: unknown key 'raduis'; did you mean 'radius'?"));
  CHECK_THAT(scene_error(R"({"light": []})"), Contains("light: unknown key 'light'; did you mean 'lights'?"));
  CHECK_THAT(scene_error(R"({"camera": {"fvo": 40}})"), Contains("did you mean 'fov'?"));
  CHECK_THAT(scene_error(R"({"materials": {"m": {"colour": 1}}})"), Contains("did you mean 'color'?"));
  // Nothing close: the known keys are listed.
  CHECK_THAT(scene_error(R"({"settings": {"zzzzzzzz": 1}})"), Contains("(known: size, spp, depth"));
}

TEST_CASE("scene json: wrong types and out-of-range values", "[scene]") {
  CHECK_THAT(scene_error(R"({"objects": [{"sphere": {"radius": "1"}}]})"),
             Contains("objects[0].sphere.radius: expected a number, found string \"1\""));
  CHECK_THAT(scene_error(R"({"camera": {"position": [0, 0]}})"),
             Contains("camera.position: expected an array of 3 numbers"));
  CHECK_THAT(scene_error(R"({"settings": {"spp": 2.5}})"), Contains("settings.spp: expected a whole number"));
  CHECK_THAT(scene_error(R"({"settings": {"tile": 4}})"), Contains("settings.tile: must be between 8 and 1024"));
  CHECK_THAT(scene_error(R"({"lights": {}})"), Contains("lights: expected an array"));
  CHECK_THAT(scene_error(R"({"objects": [{"sphere": {"radius": -1}}]})"),
             Contains("objects[0].sphere.radius: must be > 0"));
  CHECK_THAT(scene_error(R"({"objects": [{"sphere": {"radius": 0}}]})"), Contains("must be > 0"));
  CHECK_THAT(scene_error(R"({"lights": [{"type": "sphere", "position": [0, 0, 0], "radius": -2}]})"),
             Contains("lights[0].radius: must be > 0"));
  CHECK_THAT(scene_error(R"({"materials": {"m": {"ior": 0}}})"),
             Contains("materials.m.ior: the index of refraction must be > 0"));
  CHECK_THAT(scene_error(R"({"materials": {"m": {"ior": -1.5}}})"), Contains("must be > 0"));
  CHECK_THAT(scene_error(R"({"materials": {"m": {"kd": -0.1}}})"), Contains("materials.m.kd: must be >= 0"));
  CHECK_THAT(scene_error(R"({"materials": {"m": {"gloss": 90}}})"), Contains("0 <= angle < 90"));
  CHECK_THAT(scene_error(R"({"camera": {"position": [1, 1, 1], "look_at": [1, 1, 1]}})"),
             Contains("camera.look_at: the camera looks at its own position"));
  CHECK_THAT(scene_error(R"({"camera": {"look_at": [0, 5, 0], "position": [0, 0, 0]}})"),
             Contains("parallel to the viewing direction"));
  CHECK_THAT(scene_error(R"({"camera": {"fov": 40, "projection_distance": 1, "window": [1, 1]}})"),
             Contains("either 'fov' or 'projection_distance'"));
  CHECK_THAT(scene_error(R"({"camera": {"orientation": [0, 0, 0, 0]}})"), Contains("zero quaternion"));
  CHECK_THAT(scene_error(R"({"lights": [{"type": "rectangle", "corner": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [2, 0, 0]}]})"),
             Contains("not parallel"));
  CHECK_THAT(scene_error(R"({"lights": [{"type": "point", "position": [0, 0, 0], "samples": 4}]})"),
             Contains("lights[0].samples: unknown key 'samples'"));
  CHECK_THAT(scene_error(R"({"objects": [{"sphere": {"radius": 1}, "transform": {"scale": [1, 2, 1]}}]})"),
             Contains("objects[0]: a sphere can only be moved, rotated and scaled uniformly"));
  CHECK_THAT(scene_error(R"({"objects": [{"sphere": {"radius": 1}, "transform": {"scale": 0}}]})"),
             Contains("objects[0].transform.scale: a scale must not be 0"));
  CHECK_THAT(scene_error(R"({"objects": [{"name": "x"}]})"), Contains("objects[0]: an object needs 'mesh', 'sphere' or 'objects'"));
  CHECK_THAT(scene_error(R"({"objects": [{"sphere": {"radius": 1}, "matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]}]})"),
             Contains("objects[0].matrix[3]: the last row must be [0, 0, 0, 1]"));
}

TEST_CASE("scene json: infinite numbers are rejected wherever they are", "[scene]") {
  // nlohmann refuses 1e999 without a position; the message still has the line and the key.
  const std::string e = scene_error("{\n  \"camera\": {\n    \"position\": [0, 1e999, 0]\n  }\n}");
  CHECK_THAT(e, Contains("scene.json:3: camera.position[1]: the number 1e999 is out of range"));
  CHECK_THAT(scene_error(R"({"lights": [{"type": "point", "position": [0, 0, -1e999]}]})"),
             Contains("lights[0].position[2]: the number -1e999 is out of range"));
  // Finite as a double, infinite as a float.
  CHECK_THAT(scene_error(R"({"settings": {"ambient": [1e300, 0, 0]}})"),
             Contains("settings.ambient[0]: the number 1e+300 is out of range for a float"));
}

TEST_CASE("scene json: missing files, unknown names", "[scene]") {
  CHECK_THAT(scene_error(R"({"objects": [{"mesh": "nothere.obj"}]})"),
             Contains("objects[0].mesh: model file 'nothere.obj' not found"));
  CHECK_THAT(scene_error(R"({"materials": {"wood": {"color": {"texture": "wood.png"}}}})"),
             Contains("materials.wood.color.texture: texture file 'wood.png' not found"));
  CHECK_THAT(scene_error(R"({"materials": {"glass": {}}, "objects": [{"sphere": {"radius": 1}, "material": "glas"}]})"),
             Contains("objects[0].material: unknown material 'glas'; did you mean 'glass'?"));
  CHECK_THAT(scene_error(R"({"lights": [{"type": "spot", "position": [0, 0, 0]}]})"),
             Contains("lights[0].type: unknown light type 'spot' (known: point, rectangle, sphere, disk)"));
  CHECK_THAT(scene_error(R"({"lights": [{"type": "disc", "position": [0, 0, 0]}]})"), Contains("did you mean 'disk'?"));
  CHECK_THAT(scene_error(R"({"materials": {"m": {"kr": {"texture": "t.png", "wrap": "repeet"}}}})"),
             Contains("not found"));  // the file is checked first
  TempDir dir;
  const std::string missing = dir.file("absent.json");
  CHECK_THAT(input_error([&] { zrak::load_scene_json(missing); }), Contains(missing + ": cannot open file"));
}

TEST_CASE("scene json: a broken model or texture is reported with the element that named it", "[scene]") {
  TempDir dir;
  write(dir, "broken.obj", "this is not an obj file\n");
  write(dir, "broken.png", "not a png");
  const std::string e1 = input_error([&] { load_text(dir, R"({"objects": [{"mesh": "broken.obj"}]})"); });
  CHECK_THAT(e1, Contains("scene.json:1: objects[0].mesh: "));
  CHECK_THAT(e1, Contains("broken.obj"));
  const std::string e2 = input_error([&] {
    load_text(dir, R"({"materials": {"m": {"kd": {"texture": "broken.png"}}}})");
  });
  CHECK_THAT(e2, Contains("scene.json:1: materials.m.kd.texture: "));
  CHECK_THAT(e2, Contains("broken.png"));
  zrak::write_image(dir.file("ok.png"), 1, 1, {1, 1, 1});
  CHECK_THAT(input_error([&] { load_text(dir, R"({"materials": {"m": {"kr": {"texture": "ok.png", "wrap": "repeet"}}}})"); }),
             Contains("materials.m.kr.wrap: unknown wrap mode 'repeet'; did you mean 'repeat'?"));
  zrak::write_image(dir.file("black.png"), 1, 1, {0, 0, 0});
  CHECK_THAT(input_error([&] { load_text(dir, R"({"materials": {"m": {"ior": {"texture": "black.png"}}}})"); }),
             Contains("materials.m.ior.texture: the index of refraction must be > 0"));
}

// docs/scene-format.md stays true: every ```json block is valid JSON (fragments wrapped in the
// object they belong to), and the complete example loads with the files it names.
TEST_CASE("scene json: the examples in docs/scene-format.md", "[scene]") {
  std::ifstream in(std::string(ZRAK_SOURCE_DIR) + "/docs/scene-format.md");
  REQUIRE(in);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> blocks;
  for (size_t at = doc.find("```json\n"); at != std::string::npos; at = doc.find("```json\n", at)) {
    const size_t start = at + 8, end = doc.find("```", start);
    REQUIRE(end != std::string::npos);
    blocks.push_back(doc.substr(start, end - start));
    at = end + 3;
  }
  REQUIRE(blocks.size() >= 15);
  for (const std::string& block : blocks) {
    const size_t first = block.find_first_not_of(" \n");
    // A block starting with `"key":` is an object member; one starting with `{` is an
    // element or a whole file.
    const std::string text = block[first] == '"' ? "{" + block + "}" : block;
    INFO(block);
    CHECK(nlohmann::json::accept(text, /*ignore_comments=*/true));
  }
  const size_t complete = doc.find("## Complete example");
  REQUIRE(complete != std::string::npos);
  const size_t start = doc.find("```json\n", complete) + 8;
  TempDir dir;
  fs::create_directories(dir.path() / "models");
  fs::create_directories(dir.path() / "textures");
  fs::copy_file(std::string(ZRAK_TEST_DATA_DIR) + "/teapot/teapot.obj", dir.file("models/teapot.obj"));
  zrak::write_image(dir.file("textures/checker.png"), 2, 2, {1, 1, 1, 0, 0, 0, 0, 0, 0, 1, 1, 1});
  zrak::write_image(dir.file("textures/wet.png"), 1, 1, {0.5f, 0.5f, 0.5f});
  const Scene s = load_text(dir, doc.substr(start, doc.find("```", start) - start));
  CHECK(s.lights.size() == 4);
  CHECK(s.materials.size() == 4);  // default (replaced), floor, gold, glass
  CHECK(s.meshes.size() == 1);
  CHECK(s.spheres.size() == 3);
  CHECK(s.spheres[1].group == "ornaments");
  CHECK(s.camera.fov_y_degrees == Approx(40));
  CHECK(s.settings.width == 800);
}

// --- Moving content: sub_scenes, instances, characters ---

TEST_CASE("scene json: sub-scenes hold objects in their own space — instances place them", "[scene]") {
  TempDir dir;
  write(dir, "models/tri.obj", kTriangleObj);
  write(dir, "parts.json", R"({
    "materials": {"chrome": {"kr": 0.9}},
    "sub_scenes": {"wheel": {"objects": [{"sphere": {"radius": 0.5}, "name": "hub"}]}}})");
  const Scene s = load_text(dir, R"({
    "include": ["parts.json"],
    "materials": {"red": {"color": [1, 0, 0]}},
    "objects": [{"sphere": {"radius": 1}, "name": "static"}],
    "sub_scenes": {
      "panel": {"objects": [
        {"mesh": "models/tri.obj", "name": "face", "transform": {"translate": [0, 0, 1]}},
        {"group": "bolts", "transform": {"scale": 2}, "objects": [
          {"sphere": {"center": [1, 0, 0], "radius": 0.1}, "material": "red"}]}]}
    },
    "instances": [
      {"name": "left", "sub_scene": "panel", "transform": {"translate": [-3, 0, 0], "rotate": {"axis": [0, 1, 0], "angle": 90}}},
      {"sub_scene": "panel", "material": "chrome", "matrix": [[2, 0, 0, 1], [0, 2, 0, 2], [0, 0, 2, 3], [0, 0, 0, 1]]},
      {"sub_scene": "wheel"},
      {"sub_scene": "panel", "transform": {"scale": [1, 2, 3]}}
    ]})");
  // Static geometry is untouched by sub-scenes.
  REQUIRE(s.spheres.size() == 1);
  CHECK(s.spheres[0].name == "static");
  CHECK(s.meshes.empty());
  // Sub-scenes in file order, includes first.
  REQUIRE(s.sub_scenes.size() == 2);
  const zrak::SubScene& wheel = s.sub_scenes[0];
  const zrak::SubScene& panel = s.sub_scenes[1];
  CHECK(wheel.name == "wheel");
  REQUIRE(wheel.spheres.size() == 1);
  CHECK(wheel.spheres[0].name == "hub");
  CHECK(panel.name == "panel");
  REQUIRE(panel.meshes.size() == 1);
  CHECK(panel.meshes[0].name == "face");
  check_vec(Vec3(panel.meshes[0].world_from_object * zrak::Vec4(0, 0, 0, 1)), {0, 0, 1});
  REQUIRE(panel.spheres.size() == 1);
  CHECK(panel.spheres[0].group == "bolts");
  check_vec(panel.spheres[0].center, {2, 0, 0});  // in the sub-scene's space
  CHECK(panel.spheres[0].radius == Approx(0.2));
  CHECK(s.materials[panel.spheres[0].material].name == "red");

  REQUIRE(s.instances.size() == 4);
  const auto& left = s.instances[0];
  CHECK(left.name == "left");
  CHECK(left.sub_scene == 1);
  CHECK(left.material == -1);
  // +90° about y takes +x to −z, then −3 along x.
  check_vec(Vec3(left.world_from_object * zrak::Vec4(1, 0, 0, 1)), {-3, 0, -1});
  const auto& scaled = s.instances[1];
  CHECK(scaled.name == "panel#0");  // default: "<sub-scene>#k", the first k free
  REQUIRE(scaled.material >= 0);
  CHECK(s.materials[static_cast<size_t>(scaled.material)].name == "chrome");
  check_vec(Vec3(scaled.world_from_object * zrak::Vec4(1, 1, 1, 1)), {3, 4, 5});
  CHECK(s.instances[2].name == "wheel#0");
  CHECK(s.instances[2].sub_scene == 0);
  CHECK(s.instances[2].world_from_object == glm::mat4(1.0f));
  CHECK(s.instances[3].name == "panel#1");
  check_vec(Vec3(s.instances[3].world_from_object * zrak::Vec4(1, 1, 1, 1)), {1, 2, 3});  // non-uniform is fine
}

TEST_CASE("scene json: bad sub-scenes and instances name the file, line and element", "[scene]") {
  const std::string subs = R"("sub_scenes": {"teapot": {"objects": [{"sphere": {"radius": 1}}]}},)";
  CHECK_THAT(scene_error("{" + subs + "\n\"instances\": [\n  {\"sub_scene\": \"tepot\"}]}"),
             Contains("scene.json:3: instances[0].sub_scene: unknown sub-scene 'tepot'; did you mean 'teapot'?"));
  CHECK_THAT(scene_error(R"({"instances": [{"sub_scene": "teapot"}]})"),
             Contains("instances[0].sub_scene: unknown sub-scene 'teapot': the scene defines no \"sub_scenes\""));
  CHECK_THAT(scene_error("{" + subs + R"("instances": [{"sub_secne": "teapot"}]})"),
             Contains("instances[0].sub_secne: unknown key 'sub_secne'; did you mean 'sub_scene'?"));
  CHECK_THAT(scene_error("{" + subs + R"("instances": [{"name": "a"}]})"),
             Contains("instances[0]: missing key 'sub_scene'"));
  CHECK_THAT(scene_error("{" + subs + R"("instances": [{"sub_scene": "teapot", "material": "gold"}]})"),
             Contains("instances[0].material: unknown material 'gold'"));
  CHECK_THAT(scene_error("{" + subs + R"("instances": [{"sub_scene": "teapot", "name": "a"}, {"sub_scene": "teapot",
      "name": "a"}]})"),
             Contains("scene.json:2: instances[1].name: instance name 'a' is already used at "));
  // Empty sub-scenes, directly or through empty groups.
  CHECK_THAT(scene_error("{\"sub_scenes\": {\n  \"car\": {\"objects\": []}}}"),
             Contains("scene.json:2: sub_scenes.car: sub-scene 'car' is empty"));
  CHECK_THAT(scene_error(R"({"sub_scenes": {"car": {"objects": [{"group": "g", "objects": []}]}}})"),
             Contains("sub-scene 'car' is empty"));
  CHECK_THAT(scene_error(R"({"sub_scenes": {"car": {}}})"), Contains("sub_scenes.car: missing key 'objects'"));
  CHECK_THAT(scene_error(R"({"sub_scenes": {"car": {"objets": []}}})"), Contains("did you mean 'objects'?"));
  CHECK_THAT(scene_error(R"({"sub_scenes": []})"), Contains("sub_scenes: expected an object of named sub-scenes"));
  CHECK_THAT(scene_error(R"({"sub_scenes": {"car": {"objects": [{"sphere": {"radius": -1}}]}}})"),
             Contains("sub_scenes.car.objects[0].sphere.radius: must be > 0"));
  // Singular and near-singular transforms.
  CHECK_THAT(scene_error("{" + subs + "\n\"instances\": [{\"sub_scene\": \"teapot\",\n \"matrix\": "
                         "[[1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}]}"),
             Contains("scene.json:3: instances[0].matrix: the matrix is singular"));
  CHECK_THAT(scene_error("{" + subs + R"("instances": [{"sub_scene": "teapot", "transform": {"scale": 0}}]})"),
             Contains("instances[0].transform.scale: a scale must not be 0"));
  CHECK_THAT(scene_error("{" + subs + R"("instances": [{"sub_scene": "teapot", "transform": {"scale": 1e-30}}]})"),
             Contains("instances[0].transform: the transform is too close to singular"));
  CHECK_THAT(scene_error("{" + subs + R"("instances": [{"sub_scene": "teapot", "transform": {"translate": [1e999, 0, 0]}}]})"),
             Contains("instances[0].transform.translate[0]: the number 1e999 is out of range"));
  // One namespace across includes.
  TempDir dir;
  write(dir, "a.json", R"({"sub_scenes": {"car": {"objects": [{"sphere": {"radius": 1}}]}}})");
  CHECK_THAT(input_error([&] {
               load_text(dir, R"({"include": ["a.json"],
                 "sub_scenes": {"car": {"objects": [{"sphere": {"radius": 1}}]}}})");
             }),
             Contains("scene.json:2: sub_scenes.car: sub-scene 'car' is already defined at " + dir.file("a.json") + ":1"));
}

TEST_CASE("scene json: characters are parsed and checked for the animator", "[scene]") {
  TempDir dir;
  const std::string fox = std::string(ZRAK_TEST_DATA_DIR) + "/gltf-Fox/Fox.glb";
  const std::string text = R"({
    "characters": [
      {"name": "runner", "model": ")" + fox + R"(", "clip": "Run", "cycle": false,
       "transform": {"translate": [1, 0, 0], "scale": 0.01}},
      {"model": ")" + fox + R"(", "clip": 2},
      {"name": "idle", "model": ")" + fox + R"("}
    ]})";
  const zrak::SceneFile f = zrak::load_scene_json_full(write(dir, "scene.json", text));
  REQUIRE(f.characters.size() == 3);
  const zrak::CharacterSpec& a = f.characters[0];
  CHECK(a.name == "runner");
  CHECK(a.model == fox);
  CHECK(a.clip == "Run");
  CHECK(a.clip_index == -1);
  CHECK_FALSE(a.cycle);
  check_vec(Vec3(a.world_from_object * zrak::Vec4(100, 0, 0, 1)), {2, 0, 0});
  CHECK(a.file == dir.file("scene.json"));
  CHECK(a.line == 3);
  const zrak::CharacterSpec& b = f.characters[1];
  CHECK(b.name == "Fox");  // the model's stem
  CHECK(b.clip.empty());
  CHECK(b.clip_index == 2);
  CHECK(b.cycle);  // loops by default
  CHECK(f.characters[2].clip_index == -1);
  CHECK(f.characters[2].clip.empty());
  CHECK(f.characters[2].world_from_object == glm::mat4(1.0f));
  // load_scene_json reads (and checks) the same file.
  CHECK(zrak::load_scene_json(dir.file("scene.json")).instances.empty());

  CHECK_THAT(scene_error(R"({"characters": [{"model": "robot.glb"}]})"),
             Contains("characters[0].model: character model file 'robot.glb' not found"));
  CHECK_THAT(scene_error(R"({"characters": [{"name": "x"}]})"), Contains("characters[0]: missing key 'model'"));
  const std::string with = R"({"characters": [{"model": ")" + fox + R"(", )";
  CHECK_THAT(scene_error(with + R"("clip": -1}]})"), Contains("characters[0].clip: must be between 0 and"));
  CHECK_THAT(scene_error(with + R"("clip": 1.5}]})"), Contains("characters[0].clip: expected a clip name (string) or index"));
  CHECK_THAT(scene_error(with + R"("cycle": 1}]})"), Contains("characters[0].cycle: expected true or false"));
  CHECK_THAT(scene_error(with + R"("cycel": true}]})"), Contains("did you mean 'cycle'?"));
  CHECK_THAT(scene_error(with + R"("matrix": [[0,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]})"),
             Contains("characters[0].matrix: the matrix is singular"));
  CHECK_THAT(scene_error(R"({"characters": [{"model": ")" + fox + R"("}, {"model": ")" + fox + R"("}]})"),
             Contains("characters[1]: character name 'Fox' is already used at "));
}

TEST_CASE("scene json: scenes/instances/instances.json loads", "[scene]") {
  const Scene s = zrak::load_scene_json(std::string(ZRAK_SOURCE_DIR) + "/scenes/instances/instances.json");
  REQUIRE(s.sub_scenes.size() == 2);
  CHECK(s.sub_scenes[0].name == "teapot");
  CHECK(s.sub_scenes[0].meshes.size() == 1);
  CHECK(s.sub_scenes[1].name == "bunny");
  CHECK(s.sub_scenes[1].meshes.size() == 1);
  CHECK(s.instances.size() == 7);
  CHECK(std::count_if(s.instances.begin(), s.instances.end(), [](const zrak::Instance& i) { return i.sub_scene == 0; }) == 3);
  CHECK(std::count_if(s.instances.begin(), s.instances.end(), [](const zrak::Instance& i) { return i.material >= 0; }) >= 2);
  CHECK(s.meshes.size() == 1);  // the floor
  CHECK(s.spheres.empty());
  REQUIRE(s.lights.size() == 1);
  CHECK(s.lights[0].type == zrak::LightType::kRectangle);
}

TEST_CASE("scene json: shadow mode and alpha cut-outs", "[scene]") {
  TempDir dir;
  CHECK(load_text(dir, "{}").settings.shadows == zrak::ShadowMode::kFiltered);  // the default
  CHECK(load_text(dir, R"({"settings": {"shadows": "opaque"}})").settings.shadows == zrak::ShadowMode::kOpaque);
  CHECK(load_text(dir, R"({"settings": {"shadows": "filtered"}})").settings.shadows ==
        zrak::ShadowMode::kFiltered);
  zrak::write_image(dir.file("alpha.png"), 2, 1, {0, 0, 0, 1, 1, 1});
  const Scene s = load_text(dir, R"({"materials": {
      "leaf": {"alpha": {"texture": "alpha.png", "value": 0.8}, "alpha_mode": "mask", "alpha_cutoff": 0.3},
      "veil": {"alpha": 0.4, "alpha_mode": "blend"},
      "plain": {"color": 0.5}}})");
  REQUIRE(s.materials.size() == 4);
  const auto find = [&](const std::string& name) {
    for (const auto& m : s.materials)
      if (m.name == name) return m;
    FAIL("no material " << name);
    return zrak::Material{};
  };
  const zrak::Material leaf = find("leaf"), veil = find("veil"), plain = find("plain");
  CHECK(leaf.alpha_mode == zrak::AlphaMode::kMask);
  CHECK(leaf.alpha_cutoff == Approx(0.3));
  CHECK(leaf.alpha.constant.x == Approx(0.8));
  REQUIRE(leaf.alpha.texture >= 0);
  CHECK(s.textures[static_cast<size_t>(leaf.alpha.texture)].channels == 1);  // a scalar map
  CHECK(veil.alpha_mode == zrak::AlphaMode::kBlend);
  CHECK(veil.alpha.constant.x == Approx(0.4));
  CHECK(plain.alpha_mode == zrak::AlphaMode::kOpaque);  // the defaults
  CHECK(plain.alpha_cutoff == 0.5f);
  CHECK(plain.alpha.constant.x == 1.0f);

  CHECK_THAT(scene_error(R"({"settings": {"shadows": "soft"}})"),
             Contains("settings.shadows: unknown shadow mode 'soft'"));
  CHECK_THAT(scene_error(R"({"settings": {"shadows": 1}})"), Contains("settings.shadows: expected a string"));
  CHECK_THAT(scene_error(R"({"materials": {"m": {"alpha_mode": "clip"}}})"),
             Contains("materials.m.alpha_mode: unknown alpha mode 'clip'"));
  CHECK_THAT(scene_error(R"({"materials": {"m": {"alpha_cutoff": -0.5}}})"),
             Contains("materials.m.alpha_cutoff: must be >= 0"));
  CHECK_THAT(scene_error(R"({"materials": {"m": {"alpha": -1}}})"), Contains("materials.m.alpha: must be >= 0"));
}
