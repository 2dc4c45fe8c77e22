// BART's AFF scenes: the two shipped scenes load with BART's published triangle counts and
// the reference animation's camera and transforms (docs/bart-format.md, "Checks"); a
// hand-written scene with nested animated transforms gives hand-computed instance matrices; bad
// input is an InputError naming file and line.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "host/animated/aff.h"
#include "tests/support/input_error.h"
#include "tests/support/temp_dir.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using zrak::AffScene;
using zrak::Vec3;
using zrak::test::input_error;
using zrak::test::TempDir;

namespace {

const std::string kRobots = ZRAK_SOURCE_DIR "/scenes/bart/robots/aff/Robot.aff";
const std::string kKitchen = ZRAK_SOURCE_DIR "/scenes/bart/kitchen/aff/kitchen.aff";

std::string write(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.file(name);
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

void check_vec(const Vec3& got, const Vec3& want, double eps = 1e-5) {
  INFO("got (" << got.x << ", " << got.y << ", " << got.z << "), want (" << want.x << ", "
               << want.y << ", " << want.z << ")");
  CHECK(got.x == Approx(want.x).margin(eps));
  CHECK(got.y == Approx(want.y).margin(eps));
  CHECK(got.z == Approx(want.z).margin(eps));
}

void check_mat(const glm::mat4& got, const glm::mat4& want, double eps = 1e-5) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      INFO("column " << c << ", row " << r);
      CHECK(got[c][r] == Approx(want[c][r]).margin(eps));
    }
}

size_t triangle_count(const std::vector<zrak::MeshObject>& meshes) {
  size_t n = 0;
  for (const zrak::MeshObject& m : meshes) n += m.mesh.triangle_count();
  return n;
}

size_t animated_triangle_count(const zrak::Scene& scene) {
  size_t n = 0;
  for (const zrak::SubScene& s : scene.sub_scenes) n += triangle_count(s.meshes);
  return n;
}

int transform_index(const AffScene& aff, const std::string& name) {
  for (size_t i = 0; i < aff.transforms.size(); ++i)
    if (aff.transforms[i].name == name) return int(i);
  FAIL("no transform " << name);
  return -1;
}

int animation_index(const AffScene& aff, const std::string& name) {
  for (size_t i = 0; i < aff.animations.size(); ++i)
    if (aff.animations[i].name == name) return int(i);
  FAIL("no animation " << name);
  return -1;
}

// The camera at `frame`: eye, view direction, up (the reference's values; docs/bart-format.md).
void check_camera(const AffScene& aff, int frame, const Vec3& eye, const Vec3& dir, const Vec3& up) {
  INFO("frame " << frame);
  zrak::Scene scene = aff.scene;
  aff.apply(aff.frame_time(frame), scene);
  check_vec(scene.camera.position, eye, 1e-4);
  check_vec(scene.camera.forward, dir);
  check_vec(scene.camera.up, up);
}

}  // namespace

TEST_CASE("BART Robots loads with BART's 71,708 triangles and its animation", "[aff]") {
  const AffScene aff = zrak::load_aff(kRobots);
  // 10 robots × 6,249 animated triangles + city2's 9,218 static ones, all from `m` meshes.
  CHECK(triangle_count(aff.scene.meshes) == 9218);
  CHECK(animated_triangle_count(aff.scene) == 62490);
  CHECK(aff.scene.instances.size() == aff.scene.sub_scenes.size());
  CHECK(aff.transforms.size() == 190);
  CHECK(aff.start_time == 0.0);
  CHECK(aff.end_time == 50.0);
  CHECK(aff.frame_count == 800);
  CHECK(aff.scene.lights.size() == 1);
  CHECK(aff.scene.settings.width == 800);
  CHECK(aff.scene.settings.height == 600);
  CHECK(aff.scene.textures.size() == 44);

  check_camera(aff, 0, {-3.5f, 2, -203}, {0.058812f, 0.098707f, -0.993377f}, {-0.005843f, 0.995116f, 0.098534f});
  check_camera(aff, 400, {-3.018602f, 25.992521f, -25.448303f}, {0.052009f, 0.000108f, 0.998647f},
               {-0.000016f, 1.0f, -0.000107f});
  check_camera(aff, 700, {0, 63.035137f, -1.920545f}, {-0.300343f, -0.953800f, -0.007752f},
               {-0.922437f, 0.288381f, 0.256800f});
  check_camera(aff, 799, {0, 80, 0}, {-0.141450f, -0.985054f, 0.098288f}, {-0.936723f, 0.165301f, 0.308585f});

  // Robot2's gripper at frame 90, rotation rows as the reference prints them.
  const glm::dmat3 r = aff.animations[size_t(animation_index(aff, "grip_rot2"))].rotation[0].evaluate(
      aff.frame_time(90));
  check_vec(Vec3(r[0][0], r[1][0], r[2][0]), {0.858140f, -0.402583f, 0.318625f});
  check_vec(Vec3(r[0][1], r[1][1], r[2][1]), {0.173045f, 0.811083f, 0.558748f});
  check_vec(Vec3(r[0][2], r[1][2], r[2][2]), {-0.483374f, -0.424348f, 0.765688f});
}

TEST_CASE("BART Kitchen loads with BART's 110,561 triangles and its animation", "[aff]") {
  const AffScene aff = zrak::load_aff(kKitchen);
  CHECK(triangle_count(aff.scene.meshes) + animated_triangle_count(aff.scene) == 110561);
  CHECK(animated_triangle_count(aff.scene) == 7218);  // the toy car
  CHECK(aff.frame_count == 800);
  CHECK(aff.end_time == 20.0);
  CHECK(aff.scene.lights.size() == 6);
  check_vec(aff.scene.settings.background, {0.5f, 0.5f, 1.0f});
  check_vec(aff.ambient_light, {2.5f, 2.5f, 2.5f});
  CHECK(aff.scene.textures.size() == 8);

  // The camera path passes through its keys (t = 5 and t = 12: position and rotation keys).
  zrak::Scene scene = aff.scene;
  aff.apply(5.0, scene);
  check_vec(scene.camera.position, {3.5f, 0.2f, 0.1f});
  check_vec(scene.camera.forward, {0, 0, 1});  // −180° about −y: the −z axis turns to +z
  check_vec(scene.camera.up, {0, 1, 0});
  aff.apply(12.0, scene);
  check_vec(scene.camera.position, {1.76f, 0.21f, 1.30f});
  check_camera(aff, 0, {3.75f, 2.3f, 3.6f}, {-0.313464f, -0.419814f, -0.851761f}, {-0.127003f, 0.907444f, -0.400520f});
  check_camera(aff, 400, {3.117133f, 0.488155f, 1.05f}, {-0.619725f, -0.579259f, -0.529528f},
               {-0.452026f, 0.815011f, -0.362531f});
  check_camera(aff, 799, {3.274880f, 0.334545f, 2.980280f}, {-0.717361f, -0.462546f, 0.521003f},
               {-0.359727f, 0.886328f, 0.291580f});

  // The toy car at frame 799, scale x = 0.5 included (reference rows (−0.000003, 0, −1, 2.75),
  // (0, 1, 0, 0), (0.5, 0, −0.000006, 3.4)).
  const glm::mat4 car(aff.world_from_transform(size_t(transform_index(aff, "toycar")), aff.frame_time(799)));
  check_mat(car, glm::mat4(-0.000003f, 0, 0.5f, 0, 0, 1, 0, 0, -1, 0, -0.000006f, 0, 2.75f, 0, 3.4f, 1));
  const glm::mat4 at200(aff.world_from_transform(size_t(transform_index(aff, "toycar")), aff.frame_time(200)));
  check_vec(Vec3(at200[3]), {3.747963f, 0, 2.749714f});
}

namespace {

// World: a triangle under a static shift by 5 in x. Animated: `outer` (translation (t, 0, 0),
// clamped to [1, 2]) under xs scale 2 + shift (10, 0, 0), holding a triangle and, under
// xs rotate 90° about z + shift (0, 1, 0), `inner` (45° + 22.5°·(t − 1) about y on [1, 2]).
const char* kNested = R"(a 0 3 4
v
from 0 0 5
at 0 0 0
up 0 1 0
angle 45
hither 0.1
resolution 64 48
l 0 10 0
fm 0.1 0.1 0.1  0.5 0.5 0.5  0.2 0.2 0.2  10 0 1
xs 1 1 1  0 0 1 0  5 0 0
{
  p 3  0 0 0  1 0 0  0 1 0
}
xs 2 2 2  0 0 1 0  10 0 0
{
  x outer
  {
    m vertices 3  0 0 0  1 0 0  0 1 0  triangles 1  0 1 2
    xs 1 1 1  0 0 1 90  0 1 0
    {
      x inner
      {
        p 3  0 0 0  1 0 0  0 0 1
      }
    }
  }
}
k outer
{
  transl 4
  0  0 0 0  0 0 0
  1  1 0 0  0 0 0
  2  2 0 0  0 0 0
  3  3 0 0  0 0 0
}
k inner
{
  rot 4
  0  0 1 0 22.5  0 0 0
  1  0 1 0 45    0 0 0
  2  0 1 0 67.5  0 0 0
  3  0 1 0 90    0 0 0
}
)";

// world_from_outer(t) = T(10, 0, 0) · S(2) · T(x, 0, 0): scale 2, translation (10 + 2x, 0, 0).
glm::mat4 outer_at(float x) {
  glm::mat4 m(2.0f);
  m[3] = glm::vec4(10.0f + 2.0f * x, 0, 0, 1);
  return m;
}

// world_from_inner(t) = world_from_outer · T(0, 1, 0) · Rz(90°) · Ry(θ). Rz(90°) maps
// (a, b, c) → (−b, a, c); Ry(θ) maps x → (c, 0, −s), z → (s, 0, c); so the columns are
// 2·(0, c, −s), 2·(−1, 0, 0), 2·(0, s, c), and the origin goes to outer(0, 1, 0) = (10 + 2x, 2, 0).
glm::mat4 inner_at(float x, float degrees) {
  const float c = std::cos(glm::radians(degrees)), s = std::sin(glm::radians(degrees));
  return glm::mat4(0, 2 * c, -2 * s, 0, -2, 0, 0, 0, 0, 2 * s, 2 * c, 0, 10 + 2 * x, 2, 0, 1);
}

}  // namespace

TEST_CASE("nested animated transforms give the hand-computed instance matrices", "[aff]") {
  TempDir dir;
  const AffScene aff = zrak::load_aff(write(dir, "nested.aff", kNested));
  REQUIRE(aff.scene.meshes.size() == 1);
  check_vec(aff.scene.meshes[0].mesh.positions[1], {6, 0, 0});  // static: baked in world space
  REQUIRE(aff.scene.sub_scenes.size() == 2);
  REQUIRE(aff.scene.instances.size() == 2);
  // Sub-scenes keep their transform's own space.
  check_vec(aff.scene.sub_scenes[0].meshes[0].mesh.positions[1], {1, 0, 0});
  check_vec(aff.scene.sub_scenes[1].meshes[0].mesh.positions[2], {0, 0, 1});
  CHECK(aff.frame_count == 4);
  CHECK(aff.frame_time(3) == 3.0);
  check_vec(aff.scene.camera.position, {0, 0, 5});
  check_vec(aff.scene.camera.forward, {0, 0, -1});

  zrak::Scene scene = aff.scene;
  const struct {
    double t;
    float x, degrees;
  } cases[] = {{0.0, 1, 45}, {1.0, 1, 45}, {1.5, 1.5f, 56.25f}, {2.0, 2, 67.5f}, {3.0, 2, 67.5f}};
  for (const auto& c : cases) {
    INFO("t = " << c.t);
    aff.apply(c.t, scene);
    check_mat(scene.instances[0].world_from_object, outer_at(c.x));
    check_mat(scene.instances[1].world_from_object, inner_at(c.x, c.degrees));
  }
}

TEST_CASE("a material maps to zrak's: colour = diffuse, ks = kr = mean specular, kt, ior", "[aff]") {
  TempDir dir;
  const AffScene aff = zrak::load_aff(write(dir, "m.aff",
      "fm 0.1 0.1 0.1  0.5 0.25 0.125  0.3 0.3 0.6  20 0.5 1.5\np 3 0 0 0 1 0 0 0 1 0\n"
      "fm 0.1 0.1 0.1  0.5 0.25 0.125  0 0 0  20 0.5 0\np 3 0 0 0 1 0 0 0 1 0\n"));
  REQUIRE(aff.scene.materials.size() == 3);
  const zrak::Material& m = aff.scene.materials[aff.scene.meshes[0].triangle_material[0]];
  check_vec(m.color.constant, {0.5f, 0.25f, 0.125f});
  CHECK(m.kd.constant.x == Approx(1.0));
  CHECK(m.ks.constant.x == Approx(0.4));
  CHECK(m.kr.constant.x == Approx(0.4));
  CHECK(m.shininess.constant.x == Approx(20));
  CHECK(m.kt.constant.x == Approx(0.5));
  CHECK(m.ior.constant.x == Approx(1.5));
  CHECK(aff.scene.materials[aff.scene.meshes[1].triangle_material[0]].ior.constant.x == Approx(1.0));
}

namespace {

// The error of loading `text` as scene.aff (beside a valid include and texture).
std::string aff_error(const std::string& text) {
  TempDir dir;
  write(dir, "part.aff", "p 3 0 0 0 1 0 0 0 1 0\n");
  const std::string path = write(dir, "scene.aff", text);
  return input_error([&] { zrak::load_aff(path); });
}

}  // namespace

TEST_CASE("bad AFF input is an InputError naming file and line", "[aff]") {
  CHECK_THAT(aff_error("am 1 1 1\nfm 0.1 0.2"), Contains("scene.aff:2:") && Contains("end of file"));
  CHECK_THAT(aff_error("b 0.5 zz 1"), Contains("scene.aff:1:") && Contains("'zz'"));
  CHECK_THAT(aff_error("\nl 0 nan 0"), Contains("scene.aff:2:") && Contains("not a finite number"));
  CHECK_THAT(aff_error("\n\nfrob 1 2"), Contains("scene.aff:3:") && Contains("unknown command 'frob'"));
  CHECK_THAT(aff_error("i 0 part.aff\ni 0 missing.aff"), Contains("scene.aff:2:") && Contains("'missing.aff' not found"));
  CHECK_THAT(aff_error("m vertices 3 0 0 0 1 0 0 0 1 0\ntexturecoords 3 missing.ppm 0 0 1 0 0 1\n"
                       "triangles 1 0 1 2 0 1 2"),
             Contains("scene.aff:2:") && Contains("texture 'missing.ppm' not found"));
  CHECK_THAT(aff_error("m vertices 3 0 0 0 1 0 0 0 1 0\ntriangles 1\n0 1 3"),
             Contains("scene.aff:3:") && Contains("triangle index"));
  CHECK_THAT(aff_error("k spin\n{\nrot 3\n"), Contains("scene.aff:3:") && Contains("rot key count"));
  CHECK_THAT(aff_error("k spin\n{\nwobble 4\n"), Contains("scene.aff:3:") && Contains("unknown section 'wobble'"));
  CHECK_THAT(aff_error("x a\n{\n}\n}"), Contains("scene.aff:4:") && Contains("without an open"));
  CHECK_THAT(aff_error("\nxs 1 1 1 0 0 1 0 0 0 0\n{\np 3 0 0 0 1 0 0 0 1 0\n"),
             Contains("scene.aff:3:") && Contains("never closed"));
  CHECK_THAT(aff_error("x a p 3"), Contains("scene.aff:1:") && Contains("expected '{'"));
  CHECK_THAT(aff_error("i 0 scene.aff"), Contains("scene.aff:1:") && Contains("includes nest deeper"));
  CHECK_THAT(aff_error("v\nfrom 0 0 0\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 8 8"),
             Contains("scene.aff:7:") && Contains("'at' equals 'from'"));
  CHECK_THAT(aff_error("a 0 10 0"), Contains("scene.aff:1:") && Contains("frame count"));
}

TEST_CASE("an AFF error inside an include names the included file and its line", "[aff]") {
  TempDir dir;
  write(dir, "bad.aff", "p 3 0 0 0\n1 0 0\n0 1 inf\n");
  write(dir, "TextureFiles/broken.ppm", "P6\n4 4\n255\n");  // truncated pixel data
  write(dir, "aff/tex.aff", "m vertices 3 0 0 0 1 0 0 0 1 0\ntexturecoords 3 broken.ppm 0 0 1 0 0 1\n"
                             "triangles 1 0 1 2 0 1 2\n");
  const std::string root = write(dir, "root.aff", "i 0 bad.aff\n");
  CHECK_THAT(input_error([&] { zrak::load_aff(root); }), Contains("bad.aff:3:") && Contains("not a finite"));
  const std::string textured = dir.file("aff/tex.aff");
  CHECK_THAT(input_error([&] { zrak::load_aff(textured); }), Contains("tex.aff:2:") && Contains("broken.ppm"));
}

TEST_CASE("a k block that animates nothing is only a warning (Robots has 'old_camera')", "[aff]") {
  TempDir dir;
  const AffScene aff = zrak::load_aff(write(dir, "k.aff",
      "k nobody\n{\ntransl 4\n0 0 0 0 0 0 0\n1 1 0 0 0 0 0\n2 2 0 0 0 0 0\n3 3 0 0 0 0 0\n}\n"));
  CHECK(aff.animations.size() == 1);
  CHECK(aff.transforms.empty());
}

TEST_CASE("NFF primitives: cones, spheres, patches, textured triangles and moving lights", "[aff]") {
  TempDir dir;
  write(dir, "TextureFiles/t.ppm", std::string("P6\n1 1\n255\n") + char(255) + char(0) + char(0));
  const AffScene aff = zrak::load_aff(write(dir, "aff/prims.aff",
      "f 1 0 0  0.7 0.3 8 0 1\n"
      "c 0 0 0 1  0 2 0 1\n"                        // a cylinder: 32 quads, normals radial
      "s 1 2 3 0.5\n"
      "xs 2 2 2  0 0 1 0  0 0 0 { s 1 0 0 -1 }\n"  // inside visible: |r|, scaled
      "pp 3  0 0 0 0 0 1  1 0 0 0 0 1  0 1 0 0 0 1\n"
      "tt t.ppm  0 0 0 0 0  1 0 0 1 0  0 1 0 0 1\n"
      "la lamp 0 5 0 0.5 0.5 0.5\n"
      "k lamp { transl 4  0 0 0 0 0 0 0  1 0 1 0 0 0 0  2 0 2 0 0 0 0  3 0 3 0 0 0 0 }\n"));
  REQUIRE(aff.scene.meshes.size() == 3);
  const zrak::Mesh& cyl = aff.scene.meshes[0].mesh;
  CHECK(cyl.triangle_count() == 64);
  for (size_t v = 0; v < cyl.positions.size(); ++v) {
    const Vec3 p = cyl.positions[v], n = cyl.normals[v];
    CHECK(std::hypot(p.x, p.z) == Approx(1.0f));
    check_vec(n, Vec3(p.x, 0, p.z));  // outward, perpendicular to the axis
  }
  // Counter-clockwise seen from outside: the geometric normal points away from the axis.
  const Vec3 a = cyl.vertex(0, 0), b = cyl.vertex(0, 1), c = cyl.vertex(0, 2);
  CHECK(glm::dot(glm::cross(b - a, c - a), a) > 0.0f);

  REQUIRE(aff.scene.spheres.size() == 2);
  check_vec(aff.scene.spheres[0].center, {1, 2, 3});
  CHECK(aff.scene.spheres[1].radius == Approx(2.0f));
  check_vec(aff.scene.spheres[1].center, {2, 0, 0});
  check_vec(aff.scene.meshes[1].mesh.normals[0], {0, 0, 1});
  const zrak::Mesh& tt = aff.scene.meshes[2].mesh;
  check_vec(Vec3(tt.uvs[2], 0), {0, 0, 0});  // AFF's v = 1 (last row) is zrak's v = 0 (bottom)
  const zrak::Material& textured = aff.scene.materials[aff.scene.meshes[2].triangle_material[0]];
  CHECK(textured.color.texture == 0);
  const zrak::Material& red = aff.scene.materials[aff.scene.meshes[0].triangle_material[0]];
  CHECK(red.kd.constant.x == Approx(0.7f));
  CHECK(red.kr.constant.x == Approx(0.3f));

  zrak::Scene scene = aff.scene;
  aff.apply(1.5, scene);
  check_vec(scene.lights[0].position, {0, 1.5f, 0});
  check_vec(scene.lights[0].color, {0.5f, 0.5f, 0.5f});
}

// `tpa`: three keys at t = 0, 2, 4 with non-unit normals; evaluated as BART's reference does
// (docs/bart-format.md, "Animated triangles"): clamped outside the keys, linear between the
// pair with t_a <= t < t_b, normals normalised after. Positions and normals by hand.
TEST_CASE("animated triangles (tpa) give the hand-computed corners at any time", "[aff]") {
  TempDir dir;
  const std::string text =
      "a 0 4 5\n"
      "fm 0.1 0.1 0.1  0.8 0.8 0.8  0 0 0  1 0 1\n"
      "tpa 3\n"
      "0  0 0 0  0 0 1   1 0 0  0 0 1   0 1 0  0 0 1\n"
      "2  0 0 2  0 0 2   1 0 2  0 0 2   0 1 2  0 0 2\n"
      "4  2 0 0  1 0 0   3 0 0  1 0 0   2 1 0  1 0 0\n"
      // The same under a static transform: scale 2, then +1 in x (and one key alone).
      "xs 2 2 2 0 0 1 0 1 0 0 {\n"
      "tpa 1\n"
      "7  0 0 0  0 0 3   1 0 0  0 0 3   0 1 0  0 0 3\n"
      "tpa 2\n"
      "0  0 0 0  0 0 1   1 0 0  0 0 1   0 1 0  0 0 1\n"
      "2  0 0 2  0 0 2   1 0 2  0 0 2   0 1 2  0 0 2\n"
      "}\n";
  const AffScene aff = zrak::load_aff(write(dir, "tpa.aff", text));
  // Every tpa outside an `x` block is one deforming sub-scene, placed by an identity instance.
  REQUIRE(aff.animated_triangles.size() == 1);
  REQUIRE(aff.animated_triangles[0].triangle_count() == 3);
  REQUIRE(aff.scene.sub_scenes.size() == 1);
  CHECK(aff.scene.sub_scenes[0].name == "tpa");
  REQUIRE(aff.scene.instances.size() == 1);
  check_mat(aff.scene.instances[0].world_from_object, glm::mat4(1.0f));
  REQUIRE(aff.scene.sub_scenes[0].meshes.size() == 1);
  const zrak::Mesh& mesh0 = aff.scene.sub_scenes[0].meshes[0].mesh;
  CHECK(mesh0.positions.size() == 9);
  CHECK(mesh0.triangles.size() == 3);
  CHECK(aff.scene.meshes.empty());

  zrak::Scene scene = aff.scene;
  const zrak::Mesh& mesh = scene.sub_scenes[0].meshes[0].mesh;
  const float k = 1.0f / std::sqrt(5.0f);  // normalize(0.5, 0, 1)
  const struct {
    double t;
    Vec3 p0, p2, n0;                    // first triangle: corners 0 and 2, normal of corner 0
    Vec3 q0, qn;                        // third triangle (under xs): corner 0 and its normal
  } cases[] = {
      {-1.0, {0, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 0, 1}},   // before the first key
      {0.0, {0, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 0, 1}},
      {1.0, {0, 0, 1}, {0, 1, 1}, {0, 0, 1}, {1, 0, 2}, {0, 0, 1}},    // halfway 0 → 2
      {0.5, {0, 0, 0.5f}, {0, 1, 0.5f}, {0, 0, 1}, {1, 0, 1}, {0, 0, 1}},
      {2.0, {0, 0, 2}, {0, 1, 2}, {0, 0, 1}, {1, 0, 4}, {0, 0, 1}},    // on key 2: that key
      {3.0, {1, 0, 1}, {1, 1, 1}, {k, 0, 2 * k}, {1, 0, 4}, {0, 0, 1}},  // halfway 2 → 4
      {4.0, {2, 0, 0}, {2, 1, 0}, {1, 0, 0}, {1, 0, 4}, {0, 0, 1}},
      {9.0, {2, 0, 0}, {2, 1, 0}, {1, 0, 0}, {1, 0, 4}, {0, 0, 1}},    // after the last key
  };
  for (const auto& c : cases) {
    INFO("t = " << c.t);
    aff.apply(c.t, scene);
    check_vec(mesh.positions[0], c.p0);
    check_vec(mesh.positions[2], c.p2);
    check_vec(mesh.normals[0], c.n0);
    // The single-key triangle under xs: (0,0,0) → 2·(0,0,0) + (1,0,0), at every time.
    check_vec(mesh.positions[3], {1, 0, 0});
    check_vec(mesh.positions[4], {3, 0, 0});
    check_vec(mesh.positions[5], {1, 2, 0});
    check_vec(mesh.normals[3], {0, 0, 1});
    check_vec(mesh.positions[6], c.q0);
    check_vec(mesh.normals[6], c.qn);
  }
  // Normals too small to matter after interpolation still come out unit (BART's museum has
  // them ~1e-3 long); a zero one stays zero (the renderer shades with the face normal).
  zrak::AffTriangleKey keys[2];
  keys[0].time = 0.0f, keys[1].time = 1.0f;
  for (int c = 0; c < 3; ++c) {
    keys[0].position[c] = keys[1].position[c] = Vec3(float(c), 0, 0);
    keys[0].normal[c] = Vec3(0, 1e-3f, 0);
    keys[1].normal[c] = Vec3(0, -1e-3f, 0);
  }
  Vec3 p[3], n[3];
  zrak::evaluate_animated_triangle(keys, 2, 0.25, p, n);
  check_vec(n[0], {0, 1, 0});
  zrak::evaluate_animated_triangle(keys, 2, 0.5, p, n);
  check_vec(n[0], {0, 0, 0});
  zrak::evaluate_animated_triangle(keys, 2, 0.75, p, n);
  check_vec(n[0], {0, -1, 0});
}

TEST_CASE("tpa inside an x block moves with the block and deforms in its space", "[aff]") {
  TempDir dir;
  const AffScene aff = zrak::load_aff(write(dir, "xtpa.aff",
      "a 0 2 3\n"
      "k slide { transl 4  -1 0 0 0 0 0 0  0 0 0 0 0 0 0  2 10 0 0 0 0 0  3 10 0 0 0 0 0 }\n"
      "x slide {\n"
      "p 3 0 0 0 1 0 0 0 1 0\n"
      "tpa 2\n"
      "0  0 0 0 0 0 1  1 0 0 0 0 1  0 1 0 0 0 1\n"
      "2  0 0 4 0 0 1  1 0 4 0 0 1  0 1 4 0 0 1\n"
      "}\n"));
  REQUIRE(aff.scene.sub_scenes.size() == 2);  // the rigid `p` and the deforming `tpa`
  CHECK(aff.scene.sub_scenes[1].name == "slide/tpa");
  REQUIRE(aff.animated_triangles.size() == 1);
  CHECK(aff.animated_triangles[0].sub_scene == 1);
  REQUIRE(aff.scene.instances.size() == 2);
  zrak::Scene scene = aff.scene;
  aff.apply(1.0, scene);
  // Both instances share the block's transform; the tpa vertices move inside it.
  check_mat(scene.instances[1].world_from_object, scene.instances[0].world_from_object);
  check_vec(scene.sub_scenes[1].meshes[0].mesh.positions[1], {1, 0, 2});
}

TEST_CASE("bad tpa input is an InputError naming file and line", "[aff]") {
  CHECK_THAT(aff_error("tpa 0"), Contains("scene.aff:1:") && Contains("animated triangle key count"));
  CHECK_THAT(aff_error("tpa 2\n1 0 0 0 0 0 1 1 0 0 0 0 1 0 1 0 0 0 1\n0 0 0 0 0 0 1 1 0 0 0 0 1 0 1 0 0 0 1"),
             Contains("scene.aff:3:") && Contains("must not decrease"));
  CHECK_THAT(aff_error("tpa 1\n0 0 0 0 0 0 1 1 0 0"), Contains("end of file"));
}
