#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "host/core/image_io.h"
#include "host/scene/model.h"
#include "tests/support/input_error.h"
#include "tests/support/gltf_triangle.h"
#include "tests/support/temp_dir.h"


namespace {

constexpr double kPi = 3.14159265358979323846;

const zrak::Material& material_named(const zrak::Scene& scene, const std::string& name) {
  for (const zrak::Material& m : scene.materials)
    if (m.name == name) return m;
  FAIL("no material named " << name);
  return scene.materials[0];
}

// Triangles per material name, from triangle_material.
std::map<std::string, size_t> triangles_per_material(const zrak::Scene& scene, const zrak::MeshObject& o) {
  std::map<std::string, size_t> count;
  for (uint32_t m : o.triangle_material) {
    REQUIRE(m < scene.materials.size());
    ++count[scene.materials[m].name];
  }
  return count;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void check_rgb(const zrak::Vec3& v, float r, float g, float b) {
  CHECK(v.x == Approx(r));
  CHECK(v.y == Approx(g));
  CHECK(v.z == Approx(b));
}

// A unit quad with UVs, its two triangles in material `mat` of `mtl`.
std::string quad_obj(const std::string& mtl, const std::string& mat) {
  return "mtllib " + mtl + "\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
         "usemtl " + mat + "\nf 1/1 2/2 3/3 4/4\n";
}

std::string base64(const std::string& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t n = uint32_t(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) n |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) n |= uint32_t(uint8_t(bytes[i + 2]));
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[n & 63] : '=';
  }
  return out;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("Cornell box OBJ: 36 triangles and the .mtl's materials", "[scene]") {
  zrak::Scene scene;
  const zrak::MeshObject box = zrak::load_model(ZRAK_TEST_DATA_DIR "/cornell-box/cornell_box.obj", scene);
  CHECK(box.name == "cornell_box");
  // 36: the file's 18 quads (f lines with 4 vertices); the floor's first f is one of them.
  CHECK(box.mesh.triangle_count() == 36);
  REQUIRE(box.triangle_material.size() == 36);

  // default + the 4 materials used (blue is in the .mtl but no face uses it).
  CHECK(scene.materials.size() == 5);
  check_rgb(material_named(scene, "cornell_box.obj:white").color.constant, 1, 1, 1);
  check_rgb(material_named(scene, "cornell_box.obj:red").color.constant, 1, 0, 0);
  check_rgb(material_named(scene, "cornell_box.obj:green").color.constant, 0, 1, 0);
  check_rgb(material_named(scene, "cornell_box.obj:light").color.constant, 1, 1, 1);
  for (size_t i = 1; i < scene.materials.size(); ++i) {
    const zrak::Material& m = scene.materials[i];
    CHECK(m.kd.constant.x == 1.0f);
    CHECK(m.ks.constant.x == 0.0f);  // Ks 0 0 0 everywhere
    CHECK(m.kr.constant.x == 0.0f);
    CHECK(m.kt.constant.x == 0.0f);
    CHECK(m.color.texture == -1);
  }
  // Per usemtl block: floor 6 + ceiling 2 + back wall 2 + two blocks 10 each are white.
  const auto count = triangles_per_material(scene, box);
  CHECK(count.at("cornell_box.obj:white") == 30);
  CHECK(count.at("cornell_box.obj:red") == 2);
  CHECK(count.at("cornell_box.obj:green") == 2);
  CHECK(count.at("cornell_box.obj:light") == 2);
  CHECK(scene.textures.empty());
}

TEST_CASE("MTL: Kd, Ks, Ns, Ni, d, Tr, illum and map_Kd / map_Ks / map_d become Material fields", "[scene]") {
  zrak::test::TempDir dir;
  // 2x1 RGB texture; its linear values survive 8-bit sRGB within a step.
  zrak::write_image(dir.file("tex.png"), 2, 1, {1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f});
  zrak::write_image(dir.file("alpha.png"), 1, 1, {0.5f, 0.5f, 0.5f});
  write_text(dir.file("m.mtl"),
             "newmtl glass\nKd 0.5 0.25 1\nKs 0.2 0.4 0.6\nNs 50\nNi 1.5\nd 0.25\nillum 7\n"
             "map_Kd tex.png\nmap_Ks tex.png\n"
             "newmtl mirror\nKd 1 0 0\nTr 0.3\nNi 1.7\nillum 3\n"
             "newmtl plain\nKd 0.1 0.2 0.3\nNi 1.7\nd 0.5\nillum 2\nmap_Kd tex.png\n"
             "newmtl cutout\nd 1\nmap_d alpha.png\n");
  write_text(dir.file("m.obj"),
             "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
             "usemtl glass\nf 1/1 2/2 3/3\nusemtl mirror\nf 1/1 3/3 4/4\n"
             "usemtl plain\nf 1/1 2/2 4/4\nusemtl cutout\nf 2/2 3/3 4/4\n");
  zrak::Scene scene;
  const zrak::MeshObject o = zrak::load_model(dir.file("m.obj"), scene);
  CHECK(o.mesh.triangle_count() == 4);
  CHECK(o.mesh.uvs.size() == o.mesh.positions.size());

  const zrak::Material& glass = material_named(scene, "m.obj:glass");
  check_rgb(glass.color.constant, 0.5f, 0.25f, 1.0f);
  CHECK(glass.kd.constant.x == 1.0f);
  CHECK(glass.ks.constant.x == Approx((0.2 + 0.4 + 0.6) / 3));
  CHECK(glass.shininess.constant.x == 50.0f);
  CHECK(glass.ior.constant.x == Approx(1.5));           // illum 7 refracts
  CHECK(glass.kt.constant.x == Approx(0.75));           // 1 - d
  CHECK(glass.kr.constant.x == Approx(0.4));            // illum 7 mirrors with mean(Ks)
  REQUIRE(glass.color.texture >= 0);
  REQUIRE(glass.ks.texture >= 0);
  const zrak::Texture& kd_map = scene.textures[size_t(glass.color.texture)];
  CHECK(kd_map.channels == 3);
  CHECK(kd_map.width == 2);
  CHECK(kd_map.height == 1);
  CHECK(kd_map.texels[0] == Approx(1.0f).margin(0.005));  // left texel red
  CHECK(kd_map.texels[5] == Approx(1.0f).margin(0.005));  // right texel blue
  const zrak::Texture& ks_map = scene.textures[size_t(glass.ks.texture)];
  CHECK(ks_map.channels == 1);                             // a greyscale (mean) map for ks
  CHECK(ks_map.texels[0] == Approx(1.0f / 3).margin(0.005));

  const zrak::Material& mirror = material_named(scene, "m.obj:mirror");
  CHECK(mirror.kt.constant.x == Approx(0.3));   // Tr 0.3 = d 0.7
  CHECK(mirror.kr.constant.x == 1.0f);          // illum 3 without Ks: a full mirror
  CHECK(mirror.ior.constant.x == 1.0f);         // illum 3 does not refract
  CHECK(mirror.ks.constant.x == 0.0f);

  const zrak::Material& plain = material_named(scene, "m.obj:plain");
  CHECK(plain.kr.constant.x == 0.0f);
  CHECK(plain.kt.constant.x == Approx(0.5));
  CHECK(plain.ior.constant.x == 1.0f);          // illum 2: no refraction, Ni unused
  CHECK(plain.shininess.constant.x == zrak::Material{}.shininess.constant.x);  // no Ns: default
  CHECK(plain.color.texture == glass.color.texture);  // the same file is one texture

  const zrak::Material& cutout = material_named(scene, "m.obj:cutout");
  REQUIRE(cutout.kt.texture >= 0);
  CHECK(cutout.kt.constant.x == 1.0f);
  const zrak::Texture& kt_map = scene.textures[size_t(cutout.kt.texture)];
  CHECK(kt_map.channels == 1);
  CHECK(kt_map.texels[0] == Approx(0.5f).margin(0.005));  // 1 - d · 0.5 with d = 1
  CHECK(scene.textures.size() == 3);  // tex.png as RGB and as grey, alpha.png as kt
}

TEST_CASE("MTL: a texture that does not exist keeps the constant, and is an InputError when strict", "[scene]") {
  zrak::test::TempDir dir;
  write_text(dir.file("m.mtl"), "newmtl a\nKd 0.25 0.5 0.75\nmap_Kd textures/nothing.png\n");
  write_text(dir.file("m.obj"), quad_obj("m.mtl", "a"));
  {
    zrak::Scene scene;
    const zrak::MeshObject o = zrak::load_model(dir.file("m.obj"), scene);
    const zrak::Material& a = material_named(scene, "m.obj:a");
    CHECK(a.color.texture == -1);
    CHECK(a.color.constant == zrak::Vec3(0.25f, 0.5f, 0.75f));
    CHECK(scene.textures.empty());
  }
  zrak::Scene scene;
  scene.strict = true;
  const std::string msg = zrak::test::input_error([&] { zrak::load_model(dir.file("m.obj"), scene); });
  CHECK_THAT(msg, Catch::Contains(dir.file("m.obj")));
  CHECK_THAT(msg, Catch::Contains("material 'a'"));
  CHECK_THAT(msg, Catch::Contains("textures/nothing.png"));
  CHECK_THAT(msg, Catch::Contains(dir.file("nothing.png")));  // the second place looked in
}

TEST_CASE("MTL: a corrupt texture keeps the constant, and is an InputError naming the file when strict", "[scene]") {
  zrak::test::TempDir dir;
  write_text(dir.file("bad.png"), "this is not a PNG");
  write_text(dir.file("m.mtl"), "newmtl a\nmap_Kd bad.png\nmap_d bad.png\n");
  write_text(dir.file("m.obj"), quad_obj("m.mtl", "a"));
  {
    zrak::Scene scene;
    zrak::load_model(dir.file("m.obj"), scene);
    const zrak::Material& a = material_named(scene, "m.obj:a");
    CHECK(a.color.texture == -1);
    CHECK(a.kt.texture == -1);
    CHECK(a.kt.constant.x == 0.0f);  // d = 1: opaque, as without map_d
  }
  zrak::Scene scene;
  scene.strict = true;
  const std::string msg = zrak::test::input_error([&] { zrak::load_model(dir.file("m.obj"), scene); });
  CHECK_THAT(msg, Catch::Contains("bad.png"));
  CHECK_THAT(msg, Catch::Contains("material 'a'"));
}

TEST_CASE("Model textures: as written with backslashes as separators, then the bare name beside the model, any letter case",
          "[scene]") {
  zrak::test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "maps");
  write_text(dir.file("Wood.bmp"), "x");
  write_text(dir.file("maps/Stone.png"), "x");
  const std::string model = dir.file("m.ms3d");
  CHECK(zrak::find_model_texture(model, "Wood.bmp") == dir.file("Wood.bmp"));
  CHECK(zrak::find_model_texture(model, "data/Wood.bmp") == dir.file("Wood.bmp"));   // MilkShape's Model.ms3d
  CHECK(zrak::find_model_texture(model, ".\\wood.BMP") == dir.file("Wood.bmp"));    // Dophi.ms3d's .\dolphin.bmp
  CHECK(zrak::find_model_texture(model, "C:\\art\\WOOD.bmp") == dir.file("Wood.bmp"));
  CHECK(zrak::find_model_texture(model, "/nowhere/Wood.bmp") == dir.file("Wood.bmp"));
  CHECK(zrak::find_model_texture(model, "maps\\stone.PNG") == dir.file("maps/Stone.png"));
  std::string looked;
  CHECK(zrak::find_model_texture(model, "maps/none.png", &looked).empty());
  CHECK(looked == dir.file("maps/none.png") + ", then " + dir.file("none.png"));
  CHECK(zrak::find_model_texture(model, "").empty());
}

TEST_CASE("Names that are not UTF-8 print with their odd bytes escaped, UTF-8 as it is", "[scene]") {
  const std::string cacak = "\xC4\x8C" "a" "\xC4\x8D" "ak.png";  // Čačak
  CHECK(zrak::printable_name(cacak) == cacak);
  CHECK(zrak::printable_name("caf\xE9.png") == "caf\\xe9.png");   // Latin-1 é
  CHECK(zrak::printable_name("a\nb") == "a\\x0ab");
  CHECK(zrak::printable_name("\xC0\xAF") == "\\xc0\\xaf");       // an overlong '/'
  CHECK(zrak::printable_name("\xED\xA0\x80") == "\\xed\\xa0\\x80");  // a surrogate
  CHECK(zrak::printable_name("\xF0\x9F\x99\x82") == "\xF0\x9F\x99\x82");  // U+1F642
}

TEST_CASE("MTL: refraction with Ni <= 0 is an InputError", "[scene]") {
  zrak::test::TempDir dir;
  write_text(dir.file("m.mtl"), "newmtl a\nNi -1\nd 0.5\nillum 4\n");
  write_text(dir.file("m.obj"), quad_obj("m.mtl", "a"));
  zrak::Scene scene;
  const std::string msg = zrak::test::input_error([&] { zrak::load_model(dir.file("m.obj"), scene); });
  CHECK_THAT(msg, Catch::Contains("index of refraction"));
}

TEST_CASE("3DS: triangle counts, Phong keys and a texture named in another letter case", "[scene]") {
  zrak::Scene scene;
  // 768 triangles: tests/data/3ds/SOURCE.md (assimp's test set listing), one mesh of 768 faces.
  const zrak::MeshObject fels = zrak::load_model(ZRAK_TEST_DATA_DIR "/3ds/fels.3ds", scene);
  CHECK(fels.mesh.triangle_count() == 768);
  const zrak::Material& rock = material_named(scene, "fels.3ds:Default");
  check_rgb(rock.color.constant, 200.0f / 255, 200.0f / 255, 200.0f / 255);
  CHECK(rock.shininess.constant.x == Approx(40.0f));
  CHECK(rock.ks.constant.x == 0.0f);  // specular colour 0 (strength 0.4)

  // 12 triangles: a cube; its material names "TEST.PNG", the file is test.png.
  const zrak::MeshObject cube =
      zrak::load_model(ZRAK_TEST_DATA_DIR "/3ds/cube_with_diffuse_texture.3DS", scene);
  CHECK(cube.mesh.triangle_count() == 12);
  const zrak::Material& m = material_named(scene, "cube_with_diffuse_texture.3DS:01 - Default");
  REQUIRE(m.color.texture >= 0);
  const zrak::Texture& t = scene.textures[size_t(m.color.texture)];
  CHECK_THAT(t.path, Catch::EndsWith("test.png"));
  CHECK(t.width > 0);
  CHECK(m.ks.constant.x == Approx(229.0f / 255));  // specular 0.898 grey, strength absent (1)
}

TEST_CASE("glTF 2.0: BoxAnimated's static geometry and metallic-roughness mapping", "[scene]") {
  zrak::Scene scene;
  // 254 triangles: tests/data/gltf-box-animated/SOURCE.md (192 outer box + 62 inner box faces).
  const zrak::MeshObject box = zrak::load_model(ZRAK_TEST_DATA_DIR "/gltf-box-animated/BoxAnimated.glb", scene);
  CHECK(box.mesh.triangle_count() == 254);
  const auto count = triangles_per_material(scene, box);
  CHECK(count.at("BoxAnimated.glb:outer") == 192);
  CHECK(count.at("BoxAnimated.glb:inner") == 62);
  // outer: base colour (0.3016, 0.5335, 0.8), metallic 0, roughness 1.
  const zrak::Material& outer = material_named(scene, "BoxAnimated.glb:outer");
  check_rgb(outer.color.constant, 0.301604f, 0.533542f, 0.8f);
  CHECK(outer.kd.constant.x == 1.0f);
  CHECK(outer.kr.constant.x == 0.0f);
  CHECK(outer.ks.constant.x == 0.0f);             // 1 - roughness
  CHECK(outer.shininess.constant.x == 1.0f);      // 2/1 - 2 = 0, clamped to 1
  CHECK(outer.gloss.constant.x == Approx(kPi / 4));  // r² · 45°
}

TEST_CASE("glTF 2.0: metallic and roughness factors of a written file", "[scene]") {
  zrak::test::TempDir dir;
  // One triangle, positions as base64 (three float32 vec3: (0,0,0), (1,0,0), (0,1,0)).
  write_text(dir.file("t.gltf"), std::string(R"({
    "asset": {"version": "2.0"},)") + zrak::test::kGltfTriangleBuffers + R"(
    "materials": [{"name": "metal", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.6, 0.3, 1],
                   "metallicFactor": 0.75, "roughnessFactor": 0.5}}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
    "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})");
  zrak::Scene scene;
  const zrak::MeshObject o = zrak::load_model(dir.file("t.gltf"), scene);
  CHECK(o.mesh.triangle_count() == 1);
  const zrak::Material& m = material_named(scene, "t.gltf:metal");
  check_rgb(m.color.constant, 0.9f, 0.6f, 0.3f);
  CHECK(m.kd.constant.x == Approx(0.25));
  CHECK(m.kr.constant.x == Approx(0.75));
  CHECK(m.ks.constant.x == Approx(0.5));
  CHECK(m.shininess.constant.x == Approx(2.0 / 0.0625 - 2.0));  // 30
  CHECK(m.gloss.constant.x == Approx(0.25 * kPi / 4));
}

TEST_CASE("PLY: vertex colours are ignored — the bunny's triangle count", "[scene]") {
  zrak::test::TempDir dir;
  write_text(dir.file("q.ply"),
             "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
             "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
             "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
             "0 0 0 255 0 0\n1 0 0 255 0 0\n1 1 0 255 0 0\n0 1 0 255 0 0\n3 0 1 2\n3 0 2 3\n");
  zrak::Scene scene;
  const zrak::MeshObject q = zrak::load_model(dir.file("q.ply"), scene);
  CHECK(q.mesh.triangle_count() == 2);
  REQUIRE(scene.materials.size() == 2);
  CHECK(q.triangle_material == std::vector<uint32_t>{1, 1});
  const zrak::Vec3 c = scene.materials[1].color.constant;
  CHECK(c.x == Approx(c.y));  // Assimp's grey default, not the file's red vertices
  CHECK(c.y == Approx(c.z));

  // 69,451 triangles: ASSETS.md / scenes/bunny/SOURCE.md (the file's face count).
  const zrak::MeshObject bunny = zrak::load_model(ZRAK_SOURCE_DIR "/scenes/bunny/bun_zipper.ply", scene);
  CHECK(bunny.mesh.triangle_count() == 69451);
  CHECK(bunny.triangle_material.size() == 69451);
}

TEST_CASE("Models: .tri files use the default material — a missing model is an InputError", "[scene]") {
  zrak::test::TempDir dir;
  zrak::Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  zrak::save_tri(dir.file("t.tri"), m);
  zrak::Scene scene;
  const zrak::MeshObject o = zrak::load_model(dir.file("t.tri"), scene);
  CHECK(o.triangle_material == std::vector<uint32_t>{0});
  CHECK(scene.materials.size() == 1);

  const std::string msg = zrak::test::input_error([&] { zrak::load_model(dir.file("none.obj"), scene); });
  CHECK_THAT(msg, Catch::Contains("none.obj"));
}

TEST_CASE("glTF 2.0: an embedded (data URI) and an external base colour texture, sampler wrap, UVs", "[scene]") {
  zrak::test::TempDir dir;
  // 1x1 textures: green embedded, blue beside the file.
  zrak::write_image(dir.file("green.png"), 1, 1, {0.0f, 1.0f, 0.0f});
  zrak::write_image(dir.file("blue.png"), 1, 1, {0.0f, 0.0f, 1.0f});
  const std::string png = base64(read_bytes(dir.file("green.png")));
  // One triangle: positions (0,0,0) (1,0,0) (0,1,0), glTF UVs (0,0) (1,0) (0,1) (v down).
  const float data[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1};
  std::string buffer(sizeof data, '\0');
  std::memcpy(&buffer[0], data, sizeof data);
  write_text(dir.file("t.gltf"), R"({
    "asset": {"version": "2.0"},
    "buffers": [{"byteLength": 60, "uri": "data:application/octet-stream;base64,)" + base64(buffer) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}],
    "images": [{"uri": "data:image/png;base64,)" + png + R"("}, {"uri": "blue.png"}],
    "samplers": [{"wrapS": 33071, "wrapT": 33071}],
    "textures": [{"source": 0, "sampler": 0}, {"source": 1}],
    "materials": [{"name": "emb", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}},
                  {"name": "ext", "pbrMetallicRoughness": {"baseColorTexture": {"index": 1}}}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0},
                               {"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 1}]}],
    "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})");
  zrak::Scene scene;
  const zrak::MeshObject o = zrak::load_model(dir.file("t.gltf"), scene);
  REQUIRE(o.mesh.triangle_count() == 2);

  const zrak::Material& emb = material_named(scene, "t.gltf:emb");
  REQUIRE(emb.color.texture >= 0);
  const zrak::Texture& green = scene.textures[size_t(emb.color.texture)];
  CHECK(green.path == dir.file("t.gltf") + ":*0");
  CHECK(green.wrap == zrak::TextureWrap::kClamp);  // CLAMP_TO_EDGE
  REQUIRE(green.texels.size() == 3);
  CHECK(green.texels[1] == Approx(1.0f).margin(0.005));
  CHECK(green.texels[0] == Approx(0.0f).margin(0.005));

  const zrak::Material& ext = material_named(scene, "t.gltf:ext");
  REQUIRE(ext.color.texture >= 0);
  const zrak::Texture& blue = scene.textures[size_t(ext.color.texture)];
  CHECK_THAT(blue.path, Catch::EndsWith("blue.png"));
  CHECK(blue.wrap == zrak::TextureWrap::kRepeat);  // no sampler: REPEAT
  CHECK(blue.texels[2] == Approx(1.0f).margin(0.005));

  // Assimp flips glTF's v (origin top-left) to v = 0 at the bottom: (0,0) (1,0) (0,1) → v' = 1 - v.
  REQUIRE(o.mesh.uvs.size() == o.mesh.positions.size());
  for (size_t t = 0; t < 1; ++t)
    for (int k = 0; k < 3; ++k) {
      const zrak::Vec3 p = o.mesh.vertex(t, k);
      const zrak::Vec2 uv = o.mesh.uvs[o.mesh.triangles[t][k]];
      CHECK(uv.x == Approx(p.x));        // u = x for this triangle
      CHECK(uv.y == Approx(1.0f - p.y));  // glTF v = y, flipped
    }
}
