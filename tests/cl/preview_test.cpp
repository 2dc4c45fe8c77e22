// The preview render (colour × |N·V|) against pixels computed by hand.
#include <catch2/catch.hpp>

#include <cmath>

#include "host/render/preview.h"
#include "host/accel/ray_sets.h"
#include "host/scene/texture.h"
#include "tests/support/cl_fixture.h"

using namespace zrak;

namespace {

Vec3 pixel(const PreviewImage& im, int x, int y) {
  const float* p = &im.rgb[3 * (static_cast<size_t>(y) * im.width + x)];
  return {p[0], p[1], p[2]};
}

// The direction of the ray through pixel (x, y), as primary_rays makes it, in double.
DVec3 ray_direction(const Camera& camera, int w, int h, int x, int y) {
  const PinholeCamera c = pinhole_from(camera, w, h);
  const double sx = 2.0 * (x + 0.5) / w - 1.0, sy = 1.0 - 2.0 * (y + 0.5) / h;
  return glm::normalize(DVec3(c.forward) + sx * DVec3(c.right) + sy * DVec3(c.up));
}

}  // namespace

TEST_CASE("preview: a sphere is its colour times |N·V|, the rest the background", "[cl]") {
  Scene scene;
  Material m;
  m.color = MaterialParam::rgb({0.5f, 0.25f, 1.0f});
  scene.materials.push_back(m);
  scene.spheres.push_back({"ball", "", Vec3(0.0f), 1.0f, 1});
  scene.settings.background = {0.1f, 0.2f, 0.3f};
  const int n = 65;  // odd: the middle pixel's ray is the camera's axis
  const PreviewImage im = render_preview(test_cl_context(), scene, n, n);
  REQUIRE(im.rgb.size() == size_t(3) * n * n);

  CHECK(pixel(im, 32, 32) == Vec3(0.5f, 0.25f, 1.0f));  // N·V = 1 exactly on the axis
  CHECK(pixel(im, 0, 0) == Vec3(0.1f, 0.2f, 0.3f));
  size_t checked = 0;
  for (int y = 0; y < n; y += 3)
    for (int x = 0; x < n; x += 3) {
      // Ray from (0, 0, 5) along d against the unit sphere, in double.
      const DVec3 o(0, 0, 5), d = ray_direction(scene.camera, n, n, x, y);
      const double b = glm::dot(o, d), disc = b * b - (glm::dot(o, o) - 1.0);
      const Vec3 got = pixel(im, x, y);
      if (disc < 1e-3) {  // a miss (or too close to the silhouette to call)
        if (disc < -1e-3) CHECK(got == scene.settings.background);
        continue;
      }
      const DVec3 hit = o + (-b - std::sqrt(disc)) * d;
      const double facing = std::fabs(glm::dot(glm::normalize(hit), d));
      CAPTURE(x, y, facing, got.x);
      CHECK(got.x == Approx(0.5 * facing).margin(1e-5));
      CHECK(got.z == Approx(1.0 * facing).margin(1e-5));
      ++checked;
    }
  CHECK(checked > 60);  // the sphere covers about a fifth of the image
}

TEST_CASE("preview: a textured quad shows its texture, bilinear, times |N·V|", "[cl]") {
  Scene scene;
  Texture tex;
  tex.width = 4, tex.height = 3, tex.channels = 3;
  for (int i = 0; i < 36; ++i) tex.texels.push_back(float(i % 7) / 6.0f);
  scene.textures.push_back(tex);
  Material m;
  m.color.constant = Vec3(1.0f);
  m.color.texture = 0;
  scene.materials.push_back(m);
  // A 4×4 quad in z = 0 facing the camera, uv = ((x + 2) / 4, (y + 2) / 4).
  MeshObject quad;
  quad.mesh.positions = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
  quad.mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  quad.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  quad.triangle_material = {1, 1};
  scene.meshes.push_back(quad);
  const int n = 48;
  const PreviewImage im = render_preview(test_cl_context(), scene, n, n);

  size_t checked = 0;
  for (int y = 1; y < n; y += 5)
    for (int x = 1; x < n; x += 5) {
      const DVec3 o(0, 0, 5), d = ray_direction(scene.camera, n, n, x, y);
      const DVec3 p = o + (-5.0 / d.z) * d;  // on z = 0
      if (std::fabs(p.x) > 1.99 || std::fabs(p.y) > 1.99) continue;
      const Vec3 expect = float(std::fabs(d.z)) * sample_bilinear(tex, Vec2((p.x + 2) / 4, (p.y + 2) / 4));
      const Vec3 got = pixel(im, x, y);
      CAPTURE(x, y, expect.x, got.x);
      CHECK(got.x == Approx(expect.x).margin(1e-4));
      CHECK(got.y == Approx(expect.y).margin(1e-4));
      CHECK(got.z == Approx(expect.z).margin(1e-4));
      ++checked;
    }
  CHECK(checked > 40);
}
