// glTF 2.0 materials as model.cpp maps them onto zrak's Material (the table at the top of
// host/scene/model.cpp), from small .gltf files written here (tests/support/gltf_quad.h), and
// the texture-coordinate rotation of the host's material evaluation (host/scene/material.h).
#include <catch2/catch.hpp>

#include <cmath>

#include "host/core/image_io.h"
#include "host/scene/material.h"
#include "host/scene/model.h"
#include "host/scene/texture.h"
#include "tests/support/gltf_quad.h"
#include "tests/support/temp_dir.h"

using namespace zrak;
using namespace zrak::test;
using nlohmann::json;

namespace {

constexpr float kPi = 3.14159265358979f;

// zrak's (v-up) uv of quadrant k's centre (gltf_quad.h: 0 top left … 3 bottom right).
Vec2 centre(int k) { return Vec2(0.25f + 0.5f * float(k % 2), 1.0f - (0.25f + 0.5f * float(k / 2))); }

const Material& only_material(const Scene& scene) {
  REQUIRE(scene.materials.size() == 2);  // the default, then the file's
  return scene.materials[1];
}

const uint8_t kColours[4][4] = {{230, 40, 40, 255}, {40, 200, 60, 128}, {30, 60, 220, 20}, {250, 250, 120, 200}};

}  // namespace

TEST_CASE("glTF material: the metallicRoughness texture drives kd, kr, gloss, ks and shininess per texel", "[scene]") {
  TempDir dir;
  const uint8_t mr[4][4] = {{7, 255, 0, 255}, {7, 128, 255, 255}, {7, 40, 128, 255}, {7, 0, 64, 255}};
  const json material = {{"name", "mr"},
                         {"pbrMetallicRoughness",
                          {{"metallicFactor", 0.8}, {"roughnessFactor", 0.6}, {"metallicRoughnessTexture", {{"index", 0}}}}}};
  Scene scene;
  const MeshObject o =
      load_model(write_gltf_quad(dir.path().string(), "mr", material, {{"mr.png", 4, 4, quadrants(mr)}}, false), scene);
  const Material& m = only_material(scene);
  for (int k = 0; k < 4; ++k) {
    // B metallic, G roughness, read linearly (k / 255), times the factors.
    const float metal = 0.8f * mr[k][2] / 255.0f, rough = 0.6f * mr[k][1] / 255.0f;
    const float r4 = rough * rough * rough * rough;
    const Vec2 uv = centre(k);
    CAPTURE(k, metal, rough);
    CHECK(evaluate_scalar(m.kd, scene.textures, uv) == Approx(1.0f - metal).margin(1e-6));
    CHECK(evaluate_scalar(m.kr, scene.textures, uv) == Approx(metal).margin(1e-6));
    CHECK(evaluate_scalar(m.gloss, scene.textures, uv) == Approx(rough * rough * kPi / 4).margin(1e-6));
    CHECK(evaluate_scalar(m.ks, scene.textures, uv) == Approx(1.0f - rough).margin(1e-6));
    const float shininess = r4 > 0 ? std::min(std::max(2.0f / r4 - 2.0f, 1.0f), 10000.0f) : 10000.0f;
    CHECK(evaluate_scalar(m.shininess, scene.textures, uv) == Approx(shininess).epsilon(1e-5));
  }
  CHECK(o.mesh.tangents.empty());  // no normal map: no tangents kept
}

TEST_CASE("glTF material: occlusion, emission, alpha MASK, normal map, and data textures read linearly", "[scene]") {
  TempDir dir;
  const uint8_t ao[4][4] = {{255, 1, 2, 255}, {128, 3, 4, 255}, {0, 5, 6, 255}, {64, 7, 8, 255}};
  const uint8_t nm[4][4] = {{128, 128, 255, 255}, {200, 100, 230, 255}, {60, 128, 240, 255}, {128, 30, 220, 255}};
  const json material = {{"name", "all"},
                         {"alphaMode", "MASK"},
                         {"alphaCutoff", 0.3},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {0.9, 0.8, 0.7, 0.6}}, {"baseColorTexture", {{"index", 0}}}}},
                         {"occlusionTexture", {{"index", 1}, {"strength", 0.5}}},
                         {"emissiveFactor", {1.0, 0.5, 0.25}},
                         {"emissiveTexture", {{"index", 0}}},
                         {"normalTexture", {{"index", 2}, {"scale", 0.7}}}};
  Scene scene;
  const MeshObject o = load_model(write_gltf_quad(dir.path().string(), "all", material,
                                                  {{"c.png", 4, 4, quadrants(kColours)},
                                                   {"ao.png", 4, 4, quadrants(ao)},
                                                   {"n.png", 4, 4, quadrants(nm)}},
                                                  true),
                                  scene);
  const Material& m = only_material(scene);
  CHECK(m.alpha_mode == AlphaMode::kMask);
  CHECK(m.alpha_cutoff == Approx(0.3f));
  CHECK(m.normal_map.constant.x == Approx(0.7f));
  CHECK(m.kt.constant.x == 0.0f);  // MASK is coverage, not transmission
  for (int k = 0; k < 4; ++k) {
    const Vec2 uv = centre(k);
    CAPTURE(k);
    CHECK(evaluate_scalar(m.occlusion, scene.textures, uv) == Approx(1.0f + 0.5f * (ao[k][0] / 255.0f - 1.0f)).margin(1e-6));
    const Vec3 e = evaluate_rgb(m.emission, scene.textures, uv);
    CHECK(e.x == Approx(1.0f * srgb_to_linear(kColours[k][0] / 255.0f)).margin(1e-6));
    CHECK(e.y == Approx(0.5f * srgb_to_linear(kColours[k][1] / 255.0f)).margin(1e-6));
    CHECK(e.z == Approx(0.25f * srgb_to_linear(kColours[k][2] / 255.0f)).margin(1e-6));
    CHECK(evaluate_scalar(m.alpha, scene.textures, uv) == Approx(0.6f * kColours[k][3] / 255.0f).margin(1e-6));
    REQUIRE(m.normal_map.texture >= 0);
    MaterialParam raw = m.normal_map;
    raw.constant = Vec3(1.0f);
    const Vec3 n = evaluate_rgb(raw, scene.textures, uv);
    CHECK(n.x == Approx(nm[k][0] / 255.0f).margin(1e-6));
    CHECK(n.y == Approx(nm[k][1] / 255.0f).margin(1e-6));
    CHECK(n.z == Approx(nm[k][2] / 255.0f).margin(1e-6));
  }
  // The file's tangents, (1, 0, 0) with w = +1, arrive per vertex.
  REQUIRE(o.mesh.tangents.size() == o.mesh.positions.size());
  for (const Vec4& t : o.mesh.tangents) {
    CHECK(t.x == Approx(1.0f));
    CHECK(std::fabs(t.y) + std::fabs(t.z) < 1e-6f);
    CHECK(t.w == 1.0f);
  }
}

TEST_CASE("glTF material: tangents computed at load follow +u, with +v's handedness", "[scene]") {
  TempDir dir;
  const uint8_t flat[4][4] = {{128, 128, 255, 255}, {128, 128, 255, 255}, {128, 128, 255, 255}, {128, 128, 255, 255}};
  const json material = {{"name", "n"}, {"normalTexture", {{"index", 0}}}};
  Scene scene;
  const MeshObject o =
      load_model(write_gltf_quad(dir.path().string(), "n", material, {{"n.png", 4, 4, quadrants(flat)}}, false), scene);
  // u grows with x, zrak's v with y: t = +x; n × t = +y is +v's direction, so w = +1.
  REQUIRE(o.mesh.tangents.size() == o.mesh.positions.size());
  for (const Vec4& t : o.mesh.tangents) {
    CHECK(t.x == Approx(1.0f));
    CHECK(std::fabs(t.y) + std::fabs(t.z) < 1e-5f);
    CHECK(t.w == 1.0f);
  }
  // zrak's own generator (scene files' normal maps) agrees; a mirrored v turns w.
  Mesh mesh = o.mesh;
  mesh.tangents.clear();
  compute_tangents(mesh);
  for (const Vec4& t : mesh.tangents) CHECK((t.x == Approx(1.0f) && t.w == 1.0f));
  for (Vec2& uv : mesh.uvs) uv.y = 1.0f - uv.y;
  mesh.tangents.clear();
  compute_tangents(mesh);
  for (const Vec4& t : mesh.tangents) CHECK((t.x == Approx(1.0f) && t.w == -1.0f));
}

TEST_CASE("glTF material: BLEND is kt = 1 - alpha per texel with ior 1, KHR_materials_transmission and ior", "[scene]") {
  {
    TempDir dir;
    const json material = {{"name", "veil"},
                           {"alphaMode", "BLEND"},
                           {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 0.8}}, {"baseColorTexture", {{"index", 0}}}}}};
    Scene scene;
    load_model(write_gltf_quad(dir.path().string(), "veil", material, {{"c.png", 4, 4, quadrants(kColours)}}, false), scene);
    const Material& m = only_material(scene);
    CHECK(m.alpha_mode == AlphaMode::kBlend);
    CHECK(m.ior.constant.x == 1.0f);
    for (int k = 0; k < 4; ++k)
      CHECK(evaluate_scalar(m.kt, scene.textures, centre(k)) == Approx(1.0f - 0.8f * kColours[k][3] / 255.0f).margin(1e-6));
  }
  {
    TempDir dir;
    const json material = {{"name", "glass"},
                           {"extensions",
                            {{"KHR_materials_transmission", {{"transmissionFactor", 0.9}}}, {"KHR_materials_ior", {{"ior", 1.3}}}}}};
    Scene scene;
    load_model(write_gltf_quad(dir.path().string(), "glass", material, {}, false,
                               {"KHR_materials_transmission", "KHR_materials_ior"}),
               scene);
    const Material& m = only_material(scene);
    CHECK(m.kt.constant.x == Approx(0.9f));
    CHECK(m.ior.constant.x == Approx(1.3f));
    CHECK(m.alpha_mode == AlphaMode::kOpaque);
  }
}

TEST_CASE("glTF material: KHR_texture_transform becomes uv scale, rotation and offset in zrak's v-up frame", "[scene]") {
  TempDir dir;
  const float ou = 0.1f, ov = -0.2f, rot = 0.3f, su = 1.3f, sv = 0.7f;
  const json transform = {{"offset", {ou, ov}}, {"rotation", rot}, {"scale", {su, sv}}};
  const json material = {
      {"name", "moved"},
      {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}}}}}};
  Scene scene;
  load_model(write_gltf_quad(dir.path().string(), "moved", material, {{"c.png", 4, 4, quadrants(kColours)}}, false,
                             {"KHR_texture_transform"}),
             scene);
  const Material& m = only_material(scene);
  REQUIRE(m.color.texture >= 0);
  const Texture& tex = scene.textures[size_t(m.color.texture)];
  // Any glTF uv: the extension's st (u' = u cos + v sin, v' = -u sin + v cos, then offset),
  // sampled in glTF's frame, equals zrak's parameter at zrak's uv (v flipped).
  for (const Vec2 g : {Vec2(0.2f, 0.3f), Vec2(0.7f, 0.1f), Vec2(0.45f, 0.9f), Vec2(0.95f, 0.55f)}) {
    const float x = g.x * su, y = g.y * sv;
    const Vec2 st(x * std::cos(rot) + y * std::sin(rot) + ou, -x * std::sin(rot) + y * std::cos(rot) + ov);
    const Vec3 want = sample_bilinear(tex, Vec2(st.x, 1.0f - st.y));
    const Vec3 got = evaluate_rgb(m.color, scene.textures, Vec2(g.x, 1.0f - g.y));
    CAPTURE(g.x, g.y);
    CHECK(got.x == Approx(want.x).margin(1e-5));
    CHECK(got.y == Approx(want.y).margin(1e-5));
    CHECK(got.z == Approx(want.z).margin(1e-5));
  }
}

TEST_CASE("material evaluation: uv_rotation turns the texture coordinates, R = [cos sin; -sin cos]", "[scene]") {
  Texture t;
  t.width = 3, t.height = 2, t.channels = 1;
  t.texels = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f};
  t.wrap = TextureWrap::kRepeat;
  MaterialParam p = MaterialParam::value(2.0f);
  p.texture = 0;
  p.uv_scale = {1.5f, 0.5f};
  p.uv_offset = {0.25f, -0.1f};
  p.uv_rotation = 0.7f;
  for (const Vec2 uv : {Vec2(0.1f, 0.2f), Vec2(0.8f, 0.6f), Vec2(-0.3f, 1.7f)}) {
    const float x = uv.x * 1.5f, y = uv.y * 0.5f;
    const Vec2 st(x * std::cos(0.7f) + y * std::sin(0.7f) + 0.25f, -x * std::sin(0.7f) + y * std::cos(0.7f) - 0.1f);
    CHECK(evaluate_scalar(p, {t}, uv) == Approx(2.0f * sample_bilinear(t, st).x).margin(1e-6));
  }
}
