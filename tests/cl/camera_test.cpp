// generate_camera_rays on the device against pixel positions worked out by hand from the
// field of view: small spheres placed on the rays through chosen pixels' centres show up in
// those pixels and nowhere else.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "host/render/renderer.h"
#include "tests/support/cl_fixture.h"

using namespace zrak;

TEST_CASE("camera: spheres on hand-computed pixel rays land in those pixels", "[cl]") {
  // 32×16 pixels, 90° vertical field of view, eye at the origin looking down −z: tan 45° = 1,
  // aspect 2, so the plane z = −1 spans x ∈ [−2, 2], y ∈ [−1, 1], and pixel (x, y)'s centre
  // is at (4(x + 0.5)/32 − 2, 1 − 2(y + 0.5)/16, −1):
  //   pixel (24, 4): (1.0625, 0.4375, −1)     pixel (3, 13): (−1.5625, −0.6875, −1)
  //   pixel (16, 8): (0.0625, −0.0625, −1)
  // A sphere of radius 0.25 at 8× each point: its neighbours' rays pass ≥ 0.6 from its centre.
  constexpr int kW = 32, kH = 16;
  const std::vector<std::pair<int, int>> pixels = {{24, 4}, {3, 13}, {16, 8}};
  const std::vector<Vec3> on_plane = {
      {1.0625f, 0.4375f, -1.0f}, {-1.5625f, -0.6875f, -1.0f}, {0.0625f, -0.0625f, -1.0f}};
  Scene scene;
  scene.camera.position = {0, 0, 0};
  scene.camera.forward = {0, 0, -1};
  scene.camera.up = {0, 1, 0};
  scene.camera.fov_y_degrees = 90.0f;
  for (const Vec3& p : on_plane) {
    Sphere s;
    s.center = 8.0f * p;
    s.radius = 0.25f;
    scene.spheres.push_back(s);
  }
  Light light;
  light.position = {0, 0, 0};  // at the eye: every sphere is lit where the camera sees it
  light.color = Vec3(1.0f);
  scene.lights.push_back(light);
  RenderSettings settings;
  settings.width = kW;
  settings.height = kH;
  settings.max_depth = 0;
  settings.background = Vec3(0.0f);

  const std::vector<float> rgb = Renderer(test_cl_context(), scene).render(settings);
  REQUIRE(rgb.size() == size_t(kW) * kH * 3);
  std::set<std::pair<int, int>> lit;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const float* p = &rgb[3 * (size_t(y) * kW + x)];
      if (p[0] + p[1] + p[2] > 0.0f) lit.insert({x, y});
    }
  for (const auto& [x, y] : lit) UNSCOPED_INFO("lit: (" << x << ", " << y << ")");
  CHECK(lit == std::set<std::pair<int, int>>(pixels.begin(), pixels.end()));
  // Lit by the light, not only the ambient term: N·L = 1 where the ray meets the sphere.
  for (const auto& [x, y] : pixels) CHECK(rgb[3 * (size_t(y) * kW + x)] > 0.5f);
}
