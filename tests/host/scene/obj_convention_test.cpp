#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "host/scene/obj_convention.h"
#include "tests/support/input_error.h"
#include "tests/support/gltf_triangle.h"
#include "tests/support/temp_dir.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// Builds an OBJ's text: vertices numbered as written, faces by those numbers.
struct ObjText {
  std::ostringstream s;
  int count = 0;
  int v(double x, double y, double z) {
    s.precision(17);
    s << "v " << x << ' ' << y << ' ' << z << '\n';
    return ++count;
  }
  void f(std::initializer_list<int> ids) {
    s << 'f';
    for (int i : ids) s << ' ' << i;
    s << '\n';
  }
  void line(const std::string& l) { s << l << '\n'; }
};

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void check_vec(const zrak::Vec3& v, double x, double y, double z) {
  CHECK(v.x == Approx(x).margin(1e-5));
  CHECK(v.y == Approx(y).margin(1e-5));
  CHECK(v.z == Approx(z).margin(1e-5));
}

const zrak::Light& light_named(const zrak::Scene& s, const std::string& name) {
  for (const zrak::Light& l : s.lights)
    if (l.name == name) return l;
  FAIL("no light " << name);
  return s.lights[0];
}

// One object of each kind, values chosen so that the expected results are easy by hand.
std::string convention_obj() {
  ObjText o;
  o.line("mtllib c.mtl");
  // table: the unit quad in z = 0, material wood.
  o.line("o tableOBJ3D");
  o.line("usemtl wood");
  const int t = o.v(0, 0, 0);
  o.v(1, 0, 0), o.v(1, 1, 0), o.v(0, 1, 0);
  o.f({t, t + 1, t + 2, t + 3});
  // chair (a `g` group): two triangles in z = 1, one wood, one metal.
  o.line("g chairOBJ3D");
  const int c = o.v(0, 0, 1);
  o.v(1, 0, 1), o.v(0, 1, 1), o.v(1, 1, 1);
  o.line("usemtl wood");
  o.f({c, c + 1, c + 2});
  o.line("usemtl metal");
  o.f({c + 1, c + 3, c + 2});
  // lamp: a triangle with bounds (1,2,3)-(3,4,5): centre (2,3,4); material warm (Kd only).
  o.line("o lampPointLight");
  o.line("usemtl warm");
  const int l = o.v(1, 2, 3);
  o.v(3, 2, 3), o.v(1, 4, 5);
  o.f({l, l + 1, l + 2});
  // ceiling: a 2 x 1 rectangle in y = 5, wound so that its normal is -y; material glow (Ke 5).
  o.line("o ceilingAreaLight");
  o.line("usemtl glow");
  const int a = o.v(0, 5, 0);
  o.v(2, 5, 0), o.v(2, 5, 1), o.v(0, 5, 1);
  o.f({a, a + 1, a + 2, a + 3});
  // bulb: an octahedron of radius 0.5 around (0, 3, 0).
  o.line("o bulbSphereLight");
  o.line("usemtl warm");
  const int b = o.v(0.5, 3, 0);
  o.v(-0.5, 3, 0), o.v(0, 3.5, 0), o.v(0, 2.5, 0), o.v(0, 3, 0.5), o.v(0, 3, -0.5);
  const int px = b, nx = b + 1, py = b + 2, ny = b + 3, pz = b + 4, nz = b + 5;
  o.f({px, py, pz}), o.f({py, nx, pz}), o.f({nx, ny, pz}), o.f({ny, px, pz});
  o.f({py, px, nz}), o.f({nx, py, nz}), o.f({ny, nx, nz}), o.f({px, ny, nz});
  // spot: a regular hexagon of radius 0.5 around (1, 1, 2) in z = 2, counter-clockwise from +z.
  o.line("o spotCircleLight");
  o.line("usemtl glow");
  int h = 0;
  for (int k = 0; k < 6; ++k) {
    const int id = o.v(1 + 0.5 * std::cos(k * kPi / 3), 1 + 0.5 * std::sin(k * kPi / 3), 2);
    if (k == 0) h = id;
  }
  o.f({h, h + 1, h + 2, h + 3, h + 4, h + 5});
  // room: one triangle whose bounds are (7,-1,-1)-(12,6,3), holding no drawn object (the
  // sub-scene rules have their own test).
  o.line("o roomBBox");
  const int r = o.v(7, -1, -1);
  o.v(12, 6, 3), o.v(12, -1, 3);
  o.f({r, r + 1, r + 2});
  // helper: no suffix.
  o.line("o helper");
  const int x = o.v(5, 5, 5);
  o.v(6, 5, 5), o.v(5, 6, 5);
  o.f({x, x + 1, x + 2});
  return o.s.str();
}

const char* kConventionMtl =
    "newmtl wood\nKd 0.6 0.4 0.2\n"
    "newmtl metal\nKd 0.1 0.1 0.1\nKs 1 1 1\nillum 3\n"
    "newmtl warm\nKd 0.9 0.8 0.7\n"
    "newmtl glow\nKd 0.1 0.1 0.1\nKe 5 4 3\n";

}  // namespace

TEST_CASE("OBJ convention: each suffix gives its object, light or box", "[scene]") {
  zrak::test::TempDir dir;
  write_text(dir.file("c.mtl"), kConventionMtl);
  write_text(dir.file("c.obj"), convention_obj());
  REQUIRE(zrak::uses_obj_convention(dir.file("c.obj")));
  const zrak::Scene scene = zrak::load_obj_convention(dir.file("c.obj"));
  CHECK(scene.source == dir.file("c.obj"));

  SECTION("OBJ3D: drawn meshes with their materials; only drawn objects' materials appended") {
    REQUIRE(scene.meshes.size() == 2);
    const zrak::MeshObject& table = scene.meshes[0];
    const zrak::MeshObject& chair = scene.meshes[1];
    CHECK(table.name == "table");
    CHECK(chair.name == "chair");
    CHECK(table.mesh.triangle_count() == 2);
    CHECK(chair.mesh.triangle_count() == 2);
    CHECK(table.mesh.bounds().max.z == 0.0f);
    CHECK(chair.mesh.bounds().min.z == 1.0f);
    // default + wood + metal; warm and glow colour lights only.
    REQUIRE(scene.materials.size() == 3);
    std::set<std::string> names;
    for (const zrak::Material& m : scene.materials) names.insert(m.name);
    CHECK(names == std::set<std::string>{"default", "c.obj:wood", "c.obj:metal"});
    for (uint32_t m : table.triangle_material) CHECK(scene.materials[m].name == "c.obj:wood");
    std::multiset<std::string> chair_materials;
    for (uint32_t m : chair.triangle_material) chair_materials.insert(scene.materials[m].name);
    CHECK(chair_materials == std::multiset<std::string>{"c.obj:wood", "c.obj:metal"});
    for (const zrak::Material& m : scene.materials)
      if (m.name == "c.obj:metal") CHECK(m.kr.constant.x == 1.0f);
  }
  SECTION("lights: point, rectangle, sphere, disk") {
    REQUIRE(scene.lights.size() == 4);
    const zrak::Light& lamp = light_named(scene, "lampPointLight");
    CHECK(lamp.type == zrak::LightType::kPoint);
    check_vec(lamp.position, 2, 3, 4);
    check_vec(lamp.color, 0.9, 0.8, 0.7);  // Kd: no Ke

    const zrak::Light& ceiling = light_named(scene, "ceilingAreaLight");
    CHECK(ceiling.type == zrak::LightType::kRectangle);
    check_vec(ceiling.color, 5, 4, 3);  // Ke
    check_vec(ceiling.position, 1, 5, 0.5);
    CHECK(std::abs(glm::dot(ceiling.edge_u, ceiling.edge_v)) < 1e-6f);
    const std::multiset<float> lengths{glm::length(ceiling.edge_u), glm::length(ceiling.edge_v)};
    CHECK(*lengths.begin() == Approx(1.0));
    CHECK(*lengths.rbegin() == Approx(2.0));
    const zrak::Vec3 n = glm::normalize(glm::cross(ceiling.edge_u, ceiling.edge_v));
    check_vec(n, 0, -1, 0);  // (0,5,0) → (2,5,0) → (2,5,1) winds around -y
    check_vec(ceiling.normal, 0, -1, 0);
    // Its corners are the quad's.
    const zrak::Vec3 p0 = ceiling.position - 0.5f * (ceiling.edge_u + ceiling.edge_v);
    for (const zrak::Vec3& corner : {p0, p0 + ceiling.edge_u, p0 + ceiling.edge_v, p0 + ceiling.edge_u + ceiling.edge_v}) {
      CHECK(corner.y == Approx(5.0));
      CHECK((std::abs(corner.x) < 1e-5f || std::abs(corner.x - 2) < 1e-5f));
      CHECK((std::abs(corner.z) < 1e-5f || std::abs(corner.z - 1) < 1e-5f));
    }
    CHECK(ceiling.samples == 0);  // follows settings.area_light_samples

    const zrak::Light& bulb = light_named(scene, "bulbSphereLight");
    CHECK(bulb.type == zrak::LightType::kSphere);
    check_vec(bulb.position, 0, 3, 0);
    CHECK(bulb.radius == Approx(0.5));

    const zrak::Light& spot = light_named(scene, "spotCircleLight");
    CHECK(spot.type == zrak::LightType::kDisk);
    check_vec(spot.position, 1, 1, 2);
    check_vec(spot.normal, 0, 0, 1);
    CHECK(spot.radius == Approx(0.5));
    check_vec(spot.color, 5, 4, 3);
  }
  SECTION("BBox: a sub-scene box with the object's bounds; holding nothing, no sub-scene") {
    REQUIRE(scene.sub_scene_boxes.size() == 1);
    CHECK(scene.sub_scene_boxes[0].name == "room");
    check_vec(scene.sub_scene_boxes[0].bounds.min, 7, -1, -1);
    check_vec(scene.sub_scene_boxes[0].bounds.max, 12, 6, 3);
    CHECK(scene.sub_scenes.empty());
    CHECK(scene.instances.empty());
  }
  SECTION("camera: frames the drawn objects' bounds (0,0,0)-(1,1,1) from +z") {
    const double d = (std::sqrt(3.0) / 2) / std::sin(22.5 * kPi / 180);
    check_vec(scene.camera.position, 0.5, 0.5, 0.5 + d);
    check_vec(scene.camera.forward, 0, 0, -1);
    check_vec(scene.camera.up, 0, 1, 0);
  }
}

TEST_CASE("OBJ convention: uses_obj_convention reads names as Assimp does", "[scene]") {
  zrak::test::TempDir dir;
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  // `g` names are the rest of the line, `o` names its first word.
  write_text(dir.file("g.obj"), "g desk lamp PointLight\n" + tri);
  write_text(dir.file("o.obj"), "o desk PointLight\n" + tri);
  write_text(dir.file("p.ply"), "not read");
  CHECK(zrak::uses_obj_convention(dir.file("g.obj")));
  CHECK_FALSE(zrak::uses_obj_convention(dir.file("o.obj")));
  CHECK_FALSE(zrak::uses_obj_convention(ZRAK_TEST_DATA_DIR "/cornell-box/cornell_box.obj"));
  CHECK_FALSE(zrak::uses_obj_convention(dir.file("p.ply")));

  // The loader agrees: the `g` object is a light, the `o` one is ignored.
  CHECK(zrak::load_obj_convention(dir.file("g.obj")).lights.size() == 1);
  const zrak::Scene o = zrak::load_obj_convention(dir.file("o.obj"));
  CHECK(o.lights.empty());
  CHECK(o.meshes.empty());
}

TEST_CASE("OBJ convention: degenerate lights are InputErrors naming the object", "[scene]") {
  zrak::test::TempDir dir;
  write_text(dir.file("a.obj"), "o flatAreaLight\nv 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  std::string msg = zrak::test::input_error([&] { zrak::load_obj_convention(dir.file("a.obj")); });
  CHECK_THAT(msg, Catch::Contains("flatAreaLight"));
  write_text(dir.file("s.obj"), "o dotCircleLight\nv 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n");
  msg = zrak::test::input_error([&] { zrak::load_obj_convention(dir.file("s.obj")); });
  CHECK_THAT(msg, Catch::Contains("dotCircleLight"));
  const std::string none = zrak::test::input_error([&] { zrak::uses_obj_convention(dir.file("none.obj")); });
  CHECK_THAT(none, Catch::Contains("none.obj"));
}

TEST_CASE("OBJ convention: node names and transforms of another format (glTF) are honoured", "[scene]") {
  zrak::test::TempDir dir;
  // One triangle (0,0,0) (1,0,0) (0,1,0), used by two named nodes with transforms.
  write_text(dir.file("t.gltf"), std::string(R"({
    "asset": {"version": "2.0"},)") + zrak::test::kGltfTriangleBuffers + R"(
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"name": "boxOBJ3D", "mesh": 0, "translation": [1, 2, 3], "scale": [2, 2, 2]},
              {"name": "lampPointLight", "mesh": 0, "translation": [0, 10, 0]}],
    "scenes": [{"nodes": [0, 1]}], "scene": 0})");
  const zrak::Scene scene = zrak::load_obj_convention(dir.file("t.gltf"));
  REQUIRE(scene.meshes.size() == 1);
  CHECK(scene.meshes[0].name == "box");
  const zrak::Bounds3 b = scene.meshes[0].mesh.bounds();
  check_vec(b.min, 1, 2, 3);  // translation + 2 · (0,0,0)
  check_vec(b.max, 3, 4, 3);  // translation + 2 · (1,1,0)
  for (const zrak::Vec3& n : scene.meshes[0].mesh.normals) check_vec(glm::normalize(n), 0, 0, 1);
  REQUIRE(scene.lights.size() == 1);
  check_vec(scene.lights[0].position, 0.5, 10.5, 0);
}

namespace {

void triangle(ObjText& o, const std::string& name, zrak::Vec3 a, zrak::Vec3 b, zrak::Vec3 c) {
  o.line("o " + name);
  const int i = o.v(a.x, a.y, a.z);
  o.v(b.x, b.y, b.z), o.v(c.x, c.y, c.z);
  o.f({i, i + 1, i + 2});
}

const zrak::MeshObject* mesh_named(const std::vector<zrak::MeshObject>& meshes, const std::string& name) {
  for (const zrak::MeshObject& m : meshes)
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace

TEST_CASE("OBJ convention: BBox objects make sub-scenes of the OBJ3D objects inside them", "[scene]") {
  using zrak::Vec3;
  zrak::test::TempDir dir;
  ObjText o;
  // Boxes (each a triangle spanning its bounds): car (0,0,0)-(4,2,2), centre (2,1,1); wheel
  // (0,0,0)-(1,1,1) inside car, centre (0.5,0.5,0.5); door (10,0,0)-(12,2,2), centre (11,1,1);
  // spare (20,20,20)-(21,21,21), which holds nothing.
  triangle(o, "carBBox", {0, 0, 0}, {4, 2, 2}, {4, 0, 2});
  triangle(o, "bodyOBJ3D", {1, 0.5f, 0.5f}, {3, 0.5f, 0.5f}, {3, 1.5f, 1.5f});    // car only
  triangle(o, "tyreOBJ3D", {0.2f, 0.2f, 0.2f}, {0.8f, 0.2f, 0.2f}, {0.8f, 0.8f, 0.8f});  // car and wheel
  triangle(o, "lampPointLight", {1, 1, 1}, {1.2f, 1, 1}, {1, 1.2f, 1});          // a light inside car
  triangle(o, "wheelBBox", {0, 0, 0}, {1, 1, 1}, {1, 0, 1});
  // On door's faces, one coordinate 1e-4 past them: inside within the tolerance (1e-4 × √12).
  triangle(o, "edgeOBJ3D", {10, 0, 0}, {12, 2, 2}, {12.0001f, 0, 2});
  triangle(o, "doorBBox", {10, 0, 0}, {12, 2, 2}, {12, 0, 2});
  triangle(o, "floorOBJ3D", {-5, 0, -5}, {5, 0, -5}, {5, 0, 5});             // overlaps car: static
  triangle(o, "straddleOBJ3D", {11, 1, 1}, {13, 1, 1}, {11, 1.5f, 1});       // half in door: static
  triangle(o, "spareBBox", {20, 20, 20}, {21, 21, 21}, {21, 20, 21});
  write_text(dir.file("s.obj"), o.s.str());
  const zrak::Scene scene = zrak::load_obj_convention(dir.file("s.obj"));

  // Every box is kept, in file order.
  REQUIRE(scene.sub_scene_boxes.size() == 4);
  CHECK(scene.sub_scene_boxes[0].name == "car");
  CHECK(scene.sub_scene_boxes[1].name == "wheel");
  CHECK(scene.sub_scene_boxes[2].name == "door");
  CHECK(scene.sub_scene_boxes[3].name == "spare");

  // One sub-scene and one instance per box that holds something, in box order.
  REQUIRE(scene.sub_scenes.size() == 3);
  REQUIRE(scene.instances.size() == 3);
  const char* names[] = {"car", "wheel", "door"};
  const Vec3 centres[] = {{2, 1, 1}, {0.5f, 0.5f, 0.5f}, {11, 1, 1}};
  for (size_t i = 0; i < 3; ++i) {
    INFO("sub-scene " << names[i]);
    CHECK(scene.sub_scenes[i].name == names[i]);
    CHECK(scene.sub_scenes[i].spheres.empty());
    REQUIRE(scene.sub_scenes[i].meshes.size() == 1);
    CHECK(scene.instances[i].name == names[i]);
    CHECK(scene.instances[i].sub_scene == i);
    CHECK(scene.instances[i].material == -1);
    const glm::mat4& m = scene.instances[i].world_from_object;
    CHECK(glm::mat3(m) == glm::mat3(1.0f));  // a pure translation to the box's centre
    check_vec(zrak::Vec3(m[3]), centres[i].x, centres[i].y, centres[i].z);
    CHECK(m[3][3] == 1.0f);
    CHECK(scene.sub_scenes[i].meshes[0].world_from_object == glm::mat4(1.0f));
  }
  // The innermost (smallest) box wins; vertices are in box space (minus the centre).
  const zrak::MeshObject& body = scene.sub_scenes[0].meshes[0];
  const zrak::MeshObject& tyre = scene.sub_scenes[1].meshes[0];
  const zrak::MeshObject& edge = scene.sub_scenes[2].meshes[0];
  CHECK(body.name == "body");
  CHECK(tyre.name == "tyre");
  CHECK(edge.name == "edge");
  check_vec(body.mesh.bounds().min, -1, -0.5, -0.5);
  check_vec(body.mesh.bounds().max, 1, 0.5, 0.5);
  check_vec(tyre.mesh.bounds().min, -0.3, -0.3, -0.3);
  check_vec(tyre.mesh.bounds().max, 0.3, 0.3, 0.3);
  check_vec(edge.mesh.bounds().min, -1, -1, -1);
  check_vec(edge.mesh.bounds().max, 1.0001, 1, 1);
  // Instance × box-space vertex = the file's vertex.
  check_vec(zrak::Vec3(scene.instances[0].world_from_object * zrak::Vec4(body.mesh.positions[0], 1)), 1, 0.5, 0.5);
  for (const auto* m : {&body, &tyre, &edge}) CHECK(m->triangle_material.size() == m->mesh.triangle_count());

  // Objects in no box stay static, in world space; lights are never in a sub-scene.
  REQUIRE(scene.meshes.size() == 2);
  const zrak::MeshObject* floor = mesh_named(scene.meshes, "floor");
  const zrak::MeshObject* straddle = mesh_named(scene.meshes, "straddle");
  REQUIRE(floor);
  REQUIRE(straddle);
  check_vec(floor->mesh.bounds().min, -5, 0, -5);
  check_vec(straddle->mesh.bounds().max, 13, 1.5, 1);
  REQUIRE(scene.lights.size() == 1);
  check_vec(scene.lights[0].position, 1.1, 1.1, 1);
  for (const zrak::SubScene& sub : scene.sub_scenes)
    for (const zrak::MeshObject& m : sub.meshes) CHECK(m.name != "lampPointLight");
}
