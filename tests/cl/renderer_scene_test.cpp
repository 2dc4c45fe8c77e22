// The renderer on scenes whose answer is known another way: soft shadows against the
// integral over the light, a mirror against the mirrored camera, texture maps against the
// host's material evaluation, the memory budget against an unbounded frame, real models.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "host/core/check.h"
#include "host/render/renderer.h"
#include "host/scene/material.h"
#include "host/scene/scene_file.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/render_scenes.h"
#include "tests/support/test_meshes.h"

using namespace zrak;
using namespace zrak::test;

namespace {

// The quad |x|, |y| <= half at z = 0 facing +z, with uv = ((x + half) / 2half, (y + half) / 2half).
MeshObject wall_quad(float half, uint32_t material) {
  MeshObject q;
  q.mesh.positions = {{-half, -half, 0}, {half, -half, 0}, {half, half, 0}, {-half, half, 0}};
  q.mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  q.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  q.triangle_material = {material, material};
  return q;
}

// The floor point seen through pixel (x, y) by a camera looking straight down.
DVec3 floor_point(const Camera& camera, const RenderSettings& s, int x, int y) {
  const DVec3 o(camera.position), d = ray_direction(camera, s.width, s.height, x, y);
  return o + (-o.y / d.y) * d;
}

}  // namespace

TEST_CASE("renderer: an area light's unoccluded fraction converges to the integral over the light", "[cl]") {
  // A 2 × 2 light 100 above the floor, an opaque half-plane x < 0 halfway up. From the floor
  // point (px, 0, pz) the light's point (lx, 100, lz) is hidden when the segment crosses
  // y = 50 at x < 0, i.e. lx < -px: the visible fraction is (1 + px) / 2 on |px| <= 1. The
  // light is so far that N·L is 1 within 1e-4 over it, so a pixel is E·kd·C·N·L0 × fraction.
  Scene scene;
  scene.materials.push_back(phong_material(Vec3(1.0f), 1.0f, 0.0f, 1.0f));
  scene.meshes.push_back(floor_quad(3.0f, 1));
  MeshObject blocker;
  blocker.mesh.positions = {{-500, 50, -500}, {0, 50, -500}, {0, 50, 500}, {-500, 50, 500}};
  blocker.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  blocker.triangle_material = {1, 1};
  Light area;
  area.type = LightType::kRectangle;
  area.position = {0, 100, 0};
  area.edge_u = {2, 0, 0};
  area.edge_v = {0, 0, 2};  // edge_u × edge_v = -y: it lights downwards
  area.color = Vec3(1.0f);
  area.samples = 0;  // the settings' count
  scene.lights.push_back(area);
  scene.camera.position = {0, 4, 0.0001f};
  scene.camera.forward = {0, -1, 0};
  scene.camera.up = {0, 0, -1};
  scene.camera.fov_y_degrees = 40.0f;
  RenderSettings s;
  s.width = s.height = 32;
  s.ambient = Vec3(0.0f);
  ClContext& cl = test_cl_context();

  // Without the blocker every sample reaches every point: exactly E·N·L per sample.
  const std::vector<float> open = Renderer(cl, scene).render(s);
  scene.meshes.push_back(blocker);
  Renderer renderer(cl, scene);
  std::vector<double> error;
  for (const int samples : {4, 64, 1024}) {
    s.area_light_samples = samples;
    const std::vector<float> rgb = renderer.render(s);
    double sum = 0.0;
    size_t n = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const DVec3 p = floor_point(scene.camera, s, x, y);
        const double cosine = glm::normalize(DVec3(0, 100, 0) - p).y;
        CHECK(pixel(open, s.width, x, y).x == Approx(cosine).margin(2e-4));  // fraction 1
        const double fraction = std::clamp((1.0 + p.x) / 2.0, 0.0, 1.0);
        const double got = pixel(rgb, s.width, x, y).x / cosine;
        if (fraction == 0.0 || fraction == 1.0) {
          CAPTURE(samples, x, y, p.x, got);
          CHECK(got == Approx(fraction).margin(2e-4));  // no sample crosses the edge
        } else {
          sum += std::fabs(got - fraction);
          ++n;
        }
      }
    REQUIRE(n > 100);  // the penumbra
    error.push_back(sum / n);
  }
  CAPTURE(error[0], error[1], error[2]);
  CHECK(error[2] < 0.02);            // converged
  CHECK(error[1] < 0.5 * error[0]);  // and converging: Monte Carlo error falls as 1/√S
  CHECK(error[2] < 0.5 * error[1]);
}

TEST_CASE("renderer: a mirror shows the scene as the mirrored camera sees it", "[cl]") {
  // A perfect mirror (kr = 1, kd = ks = 0) filling the view at z = 0; a lit ball behind the
  // camera. The mirror's image is the ball seen from the camera reflected in z = 0, left and
  // right swapped (a reflection turns a right-handed view into a left-handed one).
  Scene scene;
  scene.materials.push_back(phong_material({0.9f, 0.5f, 0.3f}, 0.8f, 0.6f, 30.0f));
  Material mirror = phong_material(Vec3(1.0f), 0.0f, 0.0f, 1.0f);
  mirror.kr = MaterialParam::value(1.0f);
  scene.materials.push_back(mirror);
  scene.spheres.push_back({"ball", "", Vec3(0.4f, 0.3f, 8.0f), 1.2f, 1});
  scene.spheres.push_back({"small", "", Vec3(-1.0f, -0.6f, 7.0f), 0.5f, 1});
  Light light;
  light.position = {3, 4, 4};
  scene.lights.push_back(light);
  scene.camera.position = {0, 0, 4};
  scene.camera.forward = {0, 0, -1};
  scene.camera.up = {0, 1, 0};
  scene.camera.fov_y_degrees = 30.0f;
  Scene mirrored = scene;
  scene.meshes.push_back(wall_quad(50.0f, 2));
  mirrored.camera.position = {0, 0, -4};
  mirrored.camera.forward = {0, 0, 1};
  RenderSettings s;
  s.width = s.height = 48;
  s.ambient = Vec3(0.1f);
  s.background = Vec3(0.2f, 0.3f, 0.4f);
  s.max_depth = 1;
  ClContext& cl = test_cl_context();
  const std::vector<float> in_mirror = Renderer(cl, scene).render(s);
  const std::vector<float> direct = Renderer(cl, mirrored).render(s);
  size_t ball = 0, differ = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const Vec3 a = pixel(in_mirror, s.width, x, y), b = pixel(direct, s.width, s.width - 1 - x, y);
      ball += b.x != 0.2f;
      // The mirror ray starts a ray epsilon off the mirror: the highlight moves a hair.
      auto near = [](float p, float q) { return std::fabs(p - q) <= 1e-3f + 5e-3f * q; };
      differ += !near(a.x, b.x) || !near(a.y, b.y) || !near(a.z, b.z);
    }
  CHECK(ball > 200);
  CHECK(differ <= 8);  // a handful of silhouette pixels where the two rays round differently
  s.max_depth = 0;     // and with no bounce left the mirror is black (kd = 0)
  const std::vector<float> no_bounce = Renderer(cl, scene).render(s);
  CHECK(*std::max_element(no_bounce.begin(), no_bounce.end()) == 0.0f);
}

TEST_CASE("renderer: greyscale maps drive kd and kr, as the host evaluates them", "[cl]") {
  Scene scene;
  Texture grey;
  grey.path = "random 5×4 greyscale";
  grey.width = 5;
  grey.height = 4;
  grey.channels = 1;
  std::mt19937 rng(3);
  for (int i = 0; i < 20; ++i) grey.texels.push_back(std::uniform_real_distribution<float>(0.1f, 1.0f)(rng));
  grey.wrap = TextureWrap::kClamp;
  scene.textures.push_back(grey);
  scene.camera.position = {0, 0, 3};
  scene.camera.fov_y_degrees = 30.0f;  // the quad |x|, |y| <= 1 fills the view
  RenderSettings s;
  s.width = s.height = 40;
  s.ambient = Vec3(1.0f);
  s.background = Vec3(0.5f, 0.7f, 0.9f);
  ClContext& cl = test_cl_context();

  for (const bool reflect : {false, true}) {
    Material m = phong_material({0.9f, 0.6f, 0.3f}, reflect ? 0.0f : 1.0f, 0.0f, 1.0f);
    MaterialParam map = MaterialParam::value(1.0f);
    map.texture = 0;
    map.uv_scale = {1.5f, 1.0f};
    map.uv_offset = {-0.2f, 0.1f};
    (reflect ? m.kr : m.kd) = map;
    Scene sc = scene;
    sc.materials.push_back(m);
    sc.meshes.push_back(wall_quad(1.0f, 1));
    const std::vector<float> rgb = Renderer(cl, sc).render(s);
    size_t checked = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const DVec3 o(sc.camera.position), d = ray_direction(sc.camera, s.width, s.height, x, y);
        const DVec3 p = o + (-o.z / d.z) * d;
        if (std::fabs(p.x) > 0.98 || std::fabs(p.y) > 0.98) continue;
        const Vec2 uv(static_cast<float>((p.x + 1) / 2), static_cast<float>((p.y + 1) / 2));
        const double k = evaluate_scalar(map, sc.textures, uv);
        // kd: ambient·kd·C; kr: the mirror ray leaves the quad for the background.
        const DVec3 expect = reflect ? k * DVec3(0.5, 0.7, 0.9) : k * DVec3(0.9, 0.6, 0.3);
        const Vec3 got = pixel(rgb, s.width, x, y);
        CAPTURE(reflect, x, y, uv.x, uv.y);
        CHECK(got.x == Approx(expect.x).margin(1e-3));
        CHECK(got.y == Approx(expect.y).margin(1e-3));
        CHECK(got.z == Approx(expect.z).margin(1e-3));
        ++checked;
      }
    CHECK(checked > 1000);
  }
}

TEST_CASE("renderer: a small memory budget gives the same image in more, smaller pieces", "[cl]") {
  // Glossy floor (8 rays a hit), a glass ball and a mirror ball to depth 4, an area light:
  // the deeper queues would grow without bound; chunked, they stay inside the budget.
  Scene scene;
  Material floor = phong_material({0.8f, 0.8f, 0.7f}, 0.6f, 0.2f, 20.0f);
  floor.kr = MaterialParam::value(0.4f);
  floor.gloss = MaterialParam::value(0.1f);
  scene.materials.push_back(floor);
  Material glass = phong_material(Vec3(1.0f), 0.05f, 0.5f, 80.0f);
  glass.kt = MaterialParam::value(0.9f);
  glass.kr = MaterialParam::value(0.1f);
  glass.ior = MaterialParam::value(1.5f);
  scene.materials.push_back(glass);
  Material chrome = phong_material(Vec3(0.9f), 0.1f, 0.5f, 60.0f);
  chrome.kr = MaterialParam::value(0.8f);
  scene.materials.push_back(chrome);
  scene.meshes.push_back(floor_quad(5.0f, 1));
  scene.spheres.push_back({"glass", "", Vec3(-0.7f, 0.7f, 0), 0.7f, 2});
  scene.spheres.push_back({"chrome", "", Vec3(0.8f, 0.6f, -0.3f), 0.6f, 3});
  Light area;
  area.type = LightType::kRectangle;
  area.position = {0, 4, 1};
  area.edge_u = {1, 0, 0};
  area.edge_v = {0, 0, 1};
  area.samples = 4;
  scene.lights.push_back(area);
  scene.camera.position = {0, 2, 5};
  scene.camera.forward = glm::normalize(Vec3(0, -2, -5));
  scene.camera.up = glm::normalize(glm::cross(glm::cross(scene.camera.forward, Vec3(0, 1, 0)), scene.camera.forward));
  RenderSettings s;
  s.width = s.height = 48;
  s.max_depth = 4;
  s.samples_per_pixel = 2;
  ClContext& cl = test_cl_context();

  RenderStats big, small;
  const std::vector<float> a = Renderer(cl, scene).render(s, &big);
  Renderer tight(cl, scene);
  const size_t budget = 256 * 1024;
  tight.set_memory_budget(budget);
  const std::vector<float> b = tight.render(s, &small);
  CHECK(big.batches == 1);
  CHECK(small.batches > 4);
  CHECK(small.queue_bytes <= budget);
  CHECK(small.secondary_rays == big.secondary_rays);
  CHECK(small.shadow_rays == big.shadow_rays);
  CHECK(big.max_depth_reached == 4);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);

  tight.set_memory_budget(4 * 1024);  // not even the pixel sums fit: a clear error
  CHECK_THROWS_WITH(tight.render(s), Catch::Contains("device memory budget of 4096 bytes holds no batch"));
}

TEST_CASE("renderer: the Cornell box, the teapot and the bunny render as real pictures", "[cl]") {
  // The Cornell box in its scene (lit from its ceiling light); the models on their own (lit
  // by the default light load_scene gives a bare model).
  for (const std::string& path : {test::source_path("scenes/cornell_spheres.json"), test::data_path("teapot/teapot.obj"),
                                  test::bunny_path()}) {
    CAPTURE(path);
    Scene scene = load_scene(path);
    RenderSettings s = scene.settings;
    s.width = s.height = 48;
    RenderStats stats;
    const std::vector<float> rgb = Renderer(test_cl_context(), scene).render(s, &stats);
    // Most of the frame is the model, shaded: many distinct values, none NaN, some lit.
    size_t drawn = 0;
    std::vector<float> values;
    for (size_t i = 0; i < rgb.size(); i += 3) {
      REQUIRE(std::isfinite(rgb[i]));
      drawn += rgb[i] != s.background.x || rgb[i + 1] != s.background.y || rgb[i + 2] != s.background.z;
      values.push_back(rgb[i] + rgb[i + 1] + rgb[i + 2]);
    }
    std::sort(values.begin(), values.end());
    const size_t distinct = std::unique(values.begin(), values.end()) - values.begin();
    CHECK(drawn > rgb.size() / 3 / 8);
    CHECK(distinct > 200);
    CHECK(values.back() > 0.3f);
    CHECK(stats.shadow_rays > 0);
  }
}
