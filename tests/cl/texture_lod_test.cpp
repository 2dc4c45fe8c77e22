// Texture level of detail in renders (docs/architecture.md, "Texture level of detail"): a
// checker floor at grazing angles converges to its mean instead of aliasing, directly and
// in a mirror (the ray cone carried through the reflection); a texture seen 1:1 or magnified
// renders exactly as level-0 bilinear filtering did before mip-maps.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "host/render/renderer.h"
#include "host/scene/material.h"
#include "host/scene/texture.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/render_scenes.h"

using namespace zrak;
using namespace zrak::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A 64×64 greyscale checker of 8×8-texel squares, 0 and 1: its mean is 0.5, and every mip
// level from 4 (4×4) on is 0.5 exactly (each of its texels averages as many 0s as 1s).
Texture checker() {
  std::vector<float> rgb;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const float v = float((x / 8 + y / 8) % 2);
      rgb.insert(rgb.end(), {v, v, v});
    }
  return make_texture("checker 64×64", 64, 64, rgb, 1);
}

// The floor y = 0, |x|, |z| <= 500, with uv = (x, z): the checker repeats every unit.
MeshObject uv_floor(uint32_t material) {
  MeshObject q;
  const float h = 500.0f;
  q.mesh.positions = {{-h, 0, -h}, {h, 0, -h}, {h, 0, h}, {-h, 0, h}};
  q.mesh.uvs = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  q.mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
  q.triangle_material = {material, material};
  return q;
}

struct FloorView {
  Scene scene;
  RenderSettings settings;
};

// A camera 1 above the floor looking 15° down along -z (the floor's far rows at grazing
// angles), or, with a mirror, along +z at a vertical mirror at z = 0.5 that shows the same
// floor as the direct view from (0, 1, 1) looking along -z. Lit by the ambient term alone:
// a pixel is the texture's value.
FloorView floor_view(bool mirror) {
  FloorView v;
  Material floor = phong_material(Vec3(1.0f), 1.0f, 0.0f, 1.0f);
  floor.color.texture = 0;
  v.scene.textures.push_back(checker());
  v.scene.materials.push_back(floor);  // after the scene's default material 0
  v.scene.meshes.push_back(uv_floor(1));
  const float down = static_cast<float>(15.0 * kPi / 180.0);
  v.scene.camera.position = {0.0f, 1.0f, 0.0f};
  v.scene.camera.forward = {0.0f, -std::sin(down), mirror ? std::cos(down) : -std::cos(down)};
  v.scene.camera.up = {0.0f, std::cos(down), mirror ? std::sin(down) : -std::sin(down)};
  v.scene.camera.fov_y_degrees = 40.0f;
  if (mirror) {
    Material m = phong_material(Vec3(1.0f), 0.0f, 0.0f, 1.0f);
    m.kr = MaterialParam::value(1.0f);
    v.scene.materials.push_back(m);
    MeshObject wall;
    wall.mesh.positions = {{-50, -50, 0.5f}, {50, -50, 0.5f}, {50, 50, 0.5f}, {-50, 50, 0.5f}};
    wall.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    wall.triangle_material = {2, 2};
    v.scene.meshes.push_back(wall);
  }
  v.settings.width = v.settings.height = 32;
  v.settings.ambient = Vec3(1.0f);
  v.settings.background = Vec3(0.0f);
  v.settings.max_depth = mirror ? 1 : 0;
  return v;
}

}  // namespace

TEST_CASE("texture LOD: a checker floor at grazing angles converges to its mean, directly and in a mirror", "[cl]") {
  ClContext& cl = test_cl_context();
  for (const bool mirror : {false, true}) {
    const FloorView v = floor_view(mirror);
    const std::vector<float> rgb = Renderer(cl, v.scene).render(v.settings);
    // The angle α between a pixel's ray and the floor: the cone's footprint on the floor is
    // pixel_spread · 1 / sin²α units (t = 1 / sin α away, stretched by 1 / sin α), and a
    // unit holds 64 texels, so λ = log2(0.0227 · 64 / sin²α) (32 rows over 40°): ≥ 5.07 for
    // α ≤ 12°, where the levels blended are exactly the mean 0.5. Bilinear level-0 samples
    // there land on squares of 0 or 1 (or between, at an edge): nowhere near the mean.
    // Tolerance 0.02: the renderer adds fixed-point sums (errors ~1e-6); anything more is a
    // filter that has not converged, e.g. a level of detail two levels too small (λ ≈ 3,
    // one-texel squares: samples 0 … 1).
    std::vector<float> far, near;
    for (int y = 0; y < v.settings.height; ++y)
      for (int x = 0; x < v.settings.width; ++x) {
        DVec3 d = ray_direction(v.scene.camera, v.settings.width, v.settings.height, x, y);
        const double alpha = std::asin(-d.y) * 180.0 / kPi;
        const float value = pixel(rgb, v.settings.width, x, y).x;
        if (alpha >= 1.0 && alpha <= 12.0) far.push_back(value);
        if (alpha >= 30.0) near.push_back(value);
      }
    CAPTURE(mirror, far.size(), near.size());
    REQUIRE(far.size() > 200);
    size_t off = 0;
    for (const float f : far) off += !(std::fabs(f - 0.5f) <= 0.02f);
    CHECK(off == 0);
    // Close by (λ ≈ 2: level 2 has 2-texel squares) the squares still show: no blur all over.
    REQUIRE(near.size() > 64);
    const auto [lo, hi] = std::minmax_element(near.begin(), near.end());
    CAPTURE(*lo, *hi);
    CHECK(*hi - *lo > 0.5f);
  }
}

TEST_CASE("texture LOD: a texture seen magnified renders exactly as level-0 bilinear", "[cl]") {
  // A 32×32 random RGB texture on a quad facing the camera, each texel 1.25 pixels wide at
  // the image's centre: λ = log2(1 / 1.25) = -0.32 there and -0.13 in the corners (farther,
  // and seen at an angle), so every pixel samples level 0 only.
  ClContext& cl = test_cl_context();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  std::vector<float> rgb(32 * 32 * 3);
  for (float& t : rgb) t = u01(rng);
  Scene scene;
  scene.textures.push_back(make_texture("random 32×32", 32, 32, rgb, 3, TextureWrap::kClamp));
  REQUIRE(scene.textures[0].mips.size() == 5);
  Material m = phong_material(Vec3(1.0f), 1.0f, 0.0f, 1.0f);
  m.color.texture = 0;
  scene.materials.push_back(m);  // material 1, after the default
  const double distance = 3.0, tan_half = std::tan(15.0 * kPi / 180.0);
  const float half = static_cast<float>(1.25 * distance * tan_half);  // 32 texels over 32 / 1.25 pixels
  MeshObject q;
  q.mesh.positions = {{-half, -half, 0}, {half, -half, 0}, {half, half, 0}, {-half, half, 0}};
  q.mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  q.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  q.triangle_material = {1, 1};
  scene.meshes.push_back(q);
  scene.camera.position = {0.0f, 0.0f, static_cast<float>(distance)};
  scene.camera.fov_y_degrees = 30.0f;
  RenderSettings s;
  s.width = s.height = 32;
  s.ambient = Vec3(1.0f);

  // The premise, by the host's level-of-detail formulas: λ ≤ 0 at every pixel.
  const float spread = std::atan(2.0f * static_cast<float>(tan_half) / 32.0f);
  const float world_area = (2 * half) * (2 * half);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const DVec3 d = ray_direction(scene.camera, s.width, s.height, x, y);
      const float t = static_cast<float>(distance / -d.z);
      const float lod = cone_lod({0, 0}, {1, 0}, {1, 1}, world_area, spread * t, static_cast<float>(d.z));
      REQUIRE(texture_lod(scene.textures[0], {1.0f, 1.0f}, lod) < -0.05f);
    }

  const std::vector<float> with_mips = Renderer(cl, scene).render(s);
  Scene level0 = scene;
  level0.textures[0].mips.clear();  // level 0 only: what every lod sampled before mip-maps
  const std::vector<float> without = Renderer(cl, level0).render(s);
  CHECK(with_mips == without);  // bit for bit
  // And both are the host's level-0 bilinear sample at the pixel's uv.
  size_t checked = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const DVec3 o(scene.camera.position), d = ray_direction(scene.camera, s.width, s.height, x, y);
      const DVec3 p = o + (-o.z / d.z) * d;
      const Vec2 uv(static_cast<float>((p.x + half) / (2 * half)), static_cast<float>((p.y + half) / (2 * half)));
      const Vec3 expect = sample_bilinear(scene.textures[0], uv), got = pixel(with_mips, s.width, x, y);
      CAPTURE(x, y, uv.x, uv.y);
      CHECK(got.x == Approx(expect.x).margin(1e-3));
      CHECK(got.y == Approx(expect.y).margin(1e-3));
      CHECK(got.z == Approx(expect.z).margin(1e-3));
      ++checked;
    }
  CHECK(checked == 32 * 32);
}
