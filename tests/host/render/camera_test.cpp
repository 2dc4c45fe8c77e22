// The camera's field of view against pixel directions worked out by hand: fov is vertical
// (docs/scene-format.md), the image plane at distance 1 spans tan(fov/2) up and down and
// aspect · tan(fov/2) left and right, and a pixel's ray passes through its centre (+0.5).
// The expected directions below are literal numbers, not pinhole_from's output.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "host/accel/ray_sets.h"
#include "host/scene/scene_json.h"
#include "tests/support/temp_dir.h"

using namespace zrak;

namespace {

// The ray through pixel (x, y) of primary_rays(c), found through its pixel index.
DevRay ray_at(const PinholeCamera& c, int x, int y) {
  std::vector<uint32_t> pixels;
  const std::vector<DevRay> rays = primary_rays(c, &pixels);
  REQUIRE(rays.size() == static_cast<size_t>(c.width) * c.height);
  for (size_t i = 0; i < rays.size(); ++i)
    if (pixels[i] == static_cast<uint32_t>(y * c.width + x)) return rays[i];
  FAIL("no ray for pixel (" << x << ", " << y << ")");
  return {};
}

// `want` need not be unit length: the ray's direction is compared with it normalised.
void check_direction(const PinholeCamera& c, int x, int y, const DVec3& want) {
  const DevRay r = ray_at(c, x, y);
  const DVec3 got(r.dir_tmax.x, r.dir_tmax.y, r.dir_tmax.z);
  const DVec3 unit = want / std::sqrt(want.x * want.x + want.y * want.y + want.z * want.z);
  INFO("pixel (" << x << ", " << y << "): got (" << got.x << ", " << got.y << ", " << got.z << "), want ("
                 << unit.x << ", " << unit.y << ", " << unit.z << ")");
  CHECK(got.x == Approx(unit.x).margin(1e-6));
  CHECK(got.y == Approx(unit.y).margin(1e-6));
  CHECK(got.z == Approx(unit.z).margin(1e-6));
}

Camera camera(const Vec3& position, const Vec3& forward, const Vec3& up, float fov_y) {
  Camera c;
  c.position = position;
  c.forward = forward;
  c.up = up;
  c.fov_y_degrees = fov_y;
  return c;
}

}  // namespace

TEST_CASE("camera: 90° vertical field of view, 4×2 pixels, looking down −z", "[camera]") {
  // tan 45° = 1, aspect 2: the plane z = −1 spans x ∈ [−2, 2], y ∈ [−1, 1]. Pixel centres are
  // at x = −1.5, −0.5, 0.5, 1.5 (columns 0 … 3) and y = 0.5, −0.5 (rows 0, 1: row 0 on top).
  const PinholeCamera c = pinhole_from(camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 90.0f), 4, 2);
  const double xs[4] = {-1.5, -0.5, 0.5, 1.5}, ys[2] = {0.5, -0.5};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) check_direction(c, x, y, DVec3(xs[x], ys[y], -1.0));
  // The same, spelled out: the top-left pixel looks up and left.
  check_direction(c, 0, 0, DVec3(-0.8017837, 0.2672612, -0.5345225));  // (−1.5, 0.5, −1) / √3.5
  const DevRay r = ray_at(c, 2, 1);
  CHECK(r.org_tmin.x == 0.0f);
  CHECK(r.org_tmin.y == 0.0f);
  CHECK(r.org_tmin.z == 0.0f);
  CHECK(r.org_tmin.w == 0.0f);
  CHECK(std::isinf(r.dir_tmax.w));
}

TEST_CASE("camera: the field of view is vertical whatever the aspect ratio", "[camera]") {
  // 2×4 pixels (taller than wide), 90°: the plane z = −1 spans y ∈ [−1, 1] still and
  // x ∈ [−0.5, 0.5]. Pixel centres x = −0.25, 0.25; y = 0.75, 0.25, −0.25, −0.75.
  const PinholeCamera c = pinhole_from(camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 90.0f), 2, 4);
  check_direction(c, 0, 0, DVec3(-0.25, 0.75, -1.0));
  check_direction(c, 1, 3, DVec3(0.25, -0.75, -1.0));
  check_direction(c, 1, 1, DVec3(0.25, 0.25, -1.0));
}

TEST_CASE("camera: 60° looking along +x from (1, 2, 3), 3×3 pixels", "[camera]") {
  // forward +x, up +y: right = forward × up = +z. tan 30° = 0.5773503; pixel centres at
  // ±2/3 of the half-extent: ±0.3849002. The middle pixel looks straight ahead.
  const PinholeCamera c = pinhole_from(camera({1, 2, 3}, {1, 0, 0}, {0, 1, 0}, 60.0f), 3, 3);
  const double k = 0.3849002;
  check_direction(c, 1, 1, DVec3(1, 0, 0));
  check_direction(c, 0, 0, DVec3(1, k, -k));   // top left: up, towards −z
  check_direction(c, 2, 0, DVec3(1, k, k));    // top right: up, towards +z
  check_direction(c, 0, 2, DVec3(1, -k, -k));
  check_direction(c, 2, 1, DVec3(1, 0, k));
  // Its angle off the axis: atan(0.3849002) = 21.0517°, not the 20° of a linear split of 60°.
  const DevRay r = ray_at(c, 2, 1);
  CHECK(std::acos(r.dir_tmax.x) * 180.0 / M_PI == Approx(21.0517).margin(1e-3));
  CHECK(r.org_tmin.x == 1.0f);
  CHECK(r.org_tmin.y == 2.0f);
  CHECK(r.org_tmin.z == 3.0f);
}

TEST_CASE("camera: a scene file's fov and the thesis's window give the same pixel rays", "[camera]") {
  // "fov": 90 and a window [4, 2] at distance 1 (fov_y = 2·atan(1) = 90°) at 4×2 pixels: each
  // pixel's centre on that window, as in the first case: (−1.5, 0.5, −1) for pixel (0, 0).
  test::TempDir dir;
  const std::vector<std::string> cameras = {
      R"("look_at": [0, 0, -10], "fov": 90)",
      R"("look_at": [0, 0, -10], "projection_distance": 1, "window": [4, 2])"};
  for (const std::string& cam : cameras) {
    INFO(cam);
    {
      std::ofstream(dir.file("scene.json")) << R"({"camera": {"position": [0, 0, 0], )" << cam << "}}";
    }
    const Scene s = load_scene_json(dir.file("scene.json"));
    const PinholeCamera c = pinhole_from(s.camera, 4, 2);
    check_direction(c, 0, 0, DVec3(-1.5, 0.5, -1.0));
    check_direction(c, 3, 0, DVec3(1.5, 0.5, -1.0));
    check_direction(c, 1, 1, DVec3(-0.5, -0.5, -1.0));
  }
}
