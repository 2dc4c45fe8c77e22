// settings.sky: a miss sees the gradient docs/scene-format.md defines, evaluated here on the
// host for every pixel's direction.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "host/render/renderer.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/render_scenes.h"

using namespace zrak;
using namespace zrak::test;

TEST_CASE("renderer: a miss sees the sky gradient from the background at the horizon to the zenith", "[cl]") {
  Scene scene;  // nothing to hit in view: one small sphere behind the camera
  Sphere behind;
  behind.center = Vec3(0.0f, 0.0f, 100.0f);
  behind.radius = 0.1f;
  scene.spheres.push_back(behind);
  scene.camera.position = Vec3(0.0f);
  scene.camera.forward = glm::normalize(Vec3(0.0f, 0.2f, -1.0f));
  scene.camera.up = glm::normalize(Vec3(0.0f, 1.0f, 0.2f));
  scene.camera.fov_y_degrees = 150.0f;  // from well below the horizon to near the zenith
  RenderSettings s;
  s.width = 9;
  s.height = 33;
  s.background = Vec3(0.8f, 0.6f, 0.4f);
  s.sky = true;
  s.sky_zenith = Vec3(0.1f, 0.2f, 0.9f);
  s.sky_up = Vec3(0.0f, 1.0f, 0.0f);
  ClContext& cl = test_cl_context();
  const std::vector<float> rgb = Renderer(cl, scene).render(s);
  int above = 0, below = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const DVec3 d = glm::normalize(ray_direction(scene.camera, s.width, s.height, x, y));
      const double h = std::clamp(d.y, -1.0, 1.0);
      const DVec3 horizon(s.background), zenith(s.sky_zenith);
      const DVec3 want = h >= 0 ? horizon + (zenith - horizon) * h : horizon * (1.0 + 0.5 * h);
      (h >= 0 ? above : below)++;
      const Vec3 got = pixel(rgb, s.width, x, y);
      CAPTURE(x, y, h);
      CHECK(got.x == Approx(want.x).margin(2e-5));
      CHECK(got.y == Approx(want.y).margin(2e-5));
      CHECK(got.z == Approx(want.z).margin(2e-5));
    }
  CHECK(above > 50);
  CHECK(below > 50);

  // Without sky, the plain background everywhere.
  s.sky = false;
  const std::vector<float> plain = Renderer(cl, scene).render(s);
  for (size_t i = 0; i < plain.size(); i += 3) CHECK(plain[i] == Approx(0.8f).margin(1e-6));
}
