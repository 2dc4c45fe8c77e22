// The renderer against the shading model's formula (docs/architecture.md, "Shading model")
// evaluated on the host in double precision.
#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "host/accel/ray_sets.h"
#include "host/render/renderer.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/render_scenes.h"

using namespace zrak;
using namespace zrak::test;

TEST_CASE("renderer: a sphere under a point light is the shading model's formula, pixel by pixel", "[cl]") {
  Scene scene;
  scene.materials.push_back(phong_material({0.8f, 0.4f, 0.2f}, 0.7f, 0.5f, 20.0f));
  scene.spheres.push_back({"ball", "", Vec3(0.0f), 1.0f, 1});
  Light light;
  light.position = {2, 3, 4};
  light.color = {1.0f, 0.9f, 0.8f};
  scene.lights.push_back(light);
  RenderSettings s;
  s.width = s.height = 48;
  s.ambient = Vec3(0.1f);
  s.background = Vec3(0.05f, 0.1f, 0.15f);
  const std::vector<float> rgb = Renderer(test_cl_context(), scene).render(s);

  const DVec3 o(scene.camera.position), lp(light.position), e(light.color), kd_c = 0.7 * DVec3(0.8, 0.4, 0.2);
  size_t lit = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const DVec3 d = ray_direction(scene.camera, s.width, s.height, x, y);
      const double t = hit_sphere(o, d, DVec3(0.0), 1.0);
      const Vec3 got = pixel(rgb, s.width, x, y);
      CAPTURE(x, y, got.x, got.y, got.z);
      if (t < 0.0) {
        CHECK(got.x == Approx(0.05).margin(1e-6));
        continue;
      }
      const DVec3 p = o + t * d, n = glm::normalize(p), l = glm::normalize(lp - p);
      if (std::fabs(glm::dot(n, d)) < 0.05) continue;  // the silhouette: too close to call
      const DVec3 expect = DVec3(0.1) * kd_c + phong(n, -d, l, e, kd_c, 0.5, 20.0);
      CHECK(got.x == Approx(expect.x).margin(1e-3));
      CHECK(got.y == Approx(expect.y).margin(1e-3));
      CHECK(got.z == Approx(expect.z).margin(1e-3));
      lit += glm::dot(n, l) > 0.0;
    }
  CHECK(lit > 200);
}

TEST_CASE("renderer: hard shadows are the ambient term exactly, lit points the formula", "[cl]") {
  Scene scene;
  scene.materials.push_back(phong_material({0.9f, 0.9f, 0.6f}, 0.8f, 0.0f, 10.0f));
  scene.meshes.push_back(floor_quad(4.0f, 1));
  scene.spheres.push_back({"occluder", "", Vec3(0, 1.5f, 0), 0.7f, 1});
  Light light;
  light.position = {0.3f, 4, 0.2f};
  scene.lights.push_back(light);
  scene.camera.position = {0, 6, 6};
  scene.camera.forward = glm::normalize(Vec3(0, -6, -6));
  scene.camera.up = glm::normalize(Vec3(0, 6, -6));
  RenderSettings s;
  s.width = s.height = 64;
  s.ambient = Vec3(0.2f);
  const std::vector<float> rgb = Renderer(test_cl_context(), scene).render(s);

  const DVec3 o(scene.camera.position), lp(light.position), c(0, 1.5, 0), kd_c = 0.8 * DVec3(0.9, 0.9, 0.6);
  size_t shadowed = 0, lit = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const DVec3 d = ray_direction(scene.camera, s.width, s.height, x, y);
      if (hit_sphere(o, d, c, 0.75) > 0.0) continue;  // the occluder itself (and near its outline)
      const double t = -o.y / d.y;                     // the floor y = 0
      const DVec3 p = o + t * d;
      if (!(t > 0.0) || std::fabs(p.x) > 3.9 || std::fabs(p.z) > 3.9) continue;
      // Does the segment to the light pass through the occluder? Skip the penumbra-thin edge.
      const DVec3 l = glm::normalize(lp - p);
      const DVec3 pc = c - p;
      const double miss = glm::length(pc - glm::dot(pc, l) * l);
      if (std::fabs(miss - 0.7) < 0.02) continue;
      const Vec3 got = pixel(rgb, s.width, x, y);
      CAPTURE(x, y, miss, got.x);
      if (miss < 0.7) {
        ++shadowed;
        const DVec3 ambient = 0.2 * kd_c;
        // Exactly the ambient term, to the fixed point of the pixel sums (2^-24).
        CHECK(std::fabs(got.x - ambient.x) <= 1e-6);
        CHECK(std::fabs(got.z - ambient.z) <= 1e-6);
      } else {
        ++lit;
        const DVec3 expect = 0.2 * kd_c + phong(DVec3(0, 1, 0), -d, l, DVec3(1.0), kd_c, 0.0, 10.0);
        CHECK(got.x == Approx(expect.x).margin(1e-3));
        CHECK(got.z == Approx(expect.z).margin(1e-3));
      }
    }
  CHECK(shadowed > 50);
  CHECK(lit > 500);
}

TEST_CASE("renderer: the same image bit for bit, twice and whatever the tile size", "[cl]") {
  Scene scene;
  scene.materials.push_back(phong_material({0.7f, 0.5f, 0.3f}, 0.9f, 0.3f, 30.0f));
  scene.meshes.push_back(floor_quad(3.0f, 1));
  scene.spheres.push_back({"a", "", Vec3(-0.8f, 0.8f, 0), 0.6f, 1});
  scene.spheres.push_back({"b", "", Vec3(0.9f, 0.5f, 0.4f), 0.5f, 1});
  Light area;
  area.type = LightType::kRectangle;
  area.position = {0, 3, 0};
  area.edge_u = {1, 0, 0};
  area.edge_v = {0, 0, 1};  // edge_u × edge_v = -y: it lights downwards
  area.samples = 8;
  scene.lights.push_back(area);
  scene.camera.position = {0, 3, 5};
  scene.camera.forward = glm::normalize(Vec3(0, -3, -5));
  scene.camera.up = glm::normalize(glm::cross(glm::cross(scene.camera.forward, Vec3(0, 1, 0)), scene.camera.forward));
  RenderSettings s;
  s.width = 40;
  s.height = 30;
  s.samples_per_pixel = 3;
  s.seed = 7;
  Renderer renderer(test_cl_context(), scene);
  s.tile_size = 8;
  const std::vector<float> a = renderer.render(s);
  const std::vector<float> b = renderer.render(s);
  s.tile_size = 64;
  const std::vector<float> c = renderer.render(s);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(a.data(), c.data(), a.size() * sizeof(float)) == 0);
  s.seed = 8;  // and the seed does matter
  const std::vector<float> d = renderer.render(s);
  CHECK(std::memcmp(a.data(), d.data(), a.size() * sizeof(float)) != 0);
}

TEST_CASE("renderer: area lights with nothing in the way light the floor with every sample", "[cl]") {
  // Without occluders every sample reaches the floor. Lights 0.01 across, 2 above: each sample
  // point is within 0.5 % of the centre, so the pixel is E·N·L towards the centre to 2e-3.
  for (const LightType type : {LightType::kRectangle, LightType::kSphere, LightType::kDisk}) {
    Scene scene;
    scene.materials.push_back(phong_material({1, 1, 1}, 1.0f, 0.0f, 1.0f));
    scene.meshes.push_back(floor_quad(2.0f, 1));
    Light area;
    area.type = type;
    area.position = {0, 2, 0};
    area.edge_u = {0.01f, 0, 0};
    area.edge_v = {0, 0, 0.01f};  // edge_u × edge_v = -y: it lights downwards
    area.radius = 0.005f;
    area.normal = {0, -1, 0};
    area.samples = 16;
    scene.lights.push_back(area);
    scene.camera.position = {0, 5, 0.001f};
    scene.camera.forward = {0, -1, 0};
    scene.camera.up = {0, 0, -1};
    RenderSettings s;
    s.width = s.height = 32;
    s.ambient = Vec3(0.0f);
    RenderStats stats;
    const std::vector<float> rgb = Renderer(test_cl_context(), scene).render(s, &stats);
    const DVec3 o(scene.camera.position);
    size_t checked = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const DVec3 d = ray_direction(scene.camera, s.width, s.height, x, y);
        const DVec3 p = o + (-o.y / d.y) * d;
        if (std::fabs(p.x) > 1.9 || std::fabs(p.z) > 1.9) continue;
        const double expect = glm::dot(DVec3(0, 1, 0), glm::normalize(DVec3(0, 2, 0) - p));  // E · N·L
        CAPTURE(static_cast<int>(type), x, y);
        CHECK(pixel(rgb, s.width, x, y).x == Approx(expect).margin(2e-3));
        ++checked;
      }
    CHECK(checked > 500);
    CHECK(stats.shadow_rays >= 16 * checked);  // 16 samples per lit point
    // Turned away (a rectangle and a disk light one side), the floor gets nothing.
    if (type != LightType::kSphere) {
      scene.lights[0].edge_v = {0, 0, -0.01f};
      scene.lights[0].normal = {0, 1, 0};
      const std::vector<float> dark = Renderer(test_cl_context(), scene).render(s);
      CHECK(*std::max_element(dark.begin(), dark.end()) == 0.0f);
    }
  }
}

namespace {

// An axis-aligned box as 12 outward-facing triangles, all of one material except the top face's two.
MeshObject box(const Vec3& lo, const Vec3& hi, uint32_t material, uint32_t top_material) {
  MeshObject b;
  for (int i = 0; i < 8; ++i) b.mesh.positions.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  // Faces counter-clockwise seen from outside: -x, +x, -y, +y (top), -z, +z.
  const glm::uvec3 tris[12] = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                               {2, 6, 7}, {2, 7, 3}, {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}};
  for (int t = 0; t < 12; ++t) {
    b.mesh.triangles.push_back(tris[t]);
    b.triangle_material.push_back(t == 6 || t == 7 ? top_material : material);
  }
  return b;
}

Material transparent(float ior, const Vec3& absorption) {
  Material m = phong_material(Vec3(1.0f), 0.0f, 0.0f, 1.0f);
  m.kt = MaterialParam::value(1.0f);
  m.ior = MaterialParam::value(ior);
  m.absorption = MaterialParam::rgb(absorption);
  return m;
}

Scene ball_behind_a_slab(bool with_slab, const Vec3& absorption) {
  Scene scene;
  scene.materials.push_back(phong_material({0.9f, 0.7f, 0.5f}, 0.8f, 0.4f, 15.0f));
  scene.materials.push_back(transparent(1.0f, absorption));
  scene.spheres.push_back({"ball", "", Vec3(0, 0, -2), 1.0f, 1});
  Light light;
  light.position = {1, 2, -1};  // behind the slab, beside the ball: the slab never shadows it
  scene.lights.push_back(light);
  if (with_slab) scene.meshes.push_back(box({-3, -3, 0.5f}, {3, 3, 0.7f}, 2, 2));
  return scene;
}

}  // namespace

TEST_CASE("renderer: a slab with η = 1 and σ = 0 is invisible — with σ > 0 it attenuates by exp(-σ·d)", "[cl]") {
  RenderSettings s;
  s.width = s.height = 40;
  s.ambient = Vec3(0.1f);
  ClContext& cl = test_cl_context();
  const std::vector<float> bare = Renderer(cl, ball_behind_a_slab(false, Vec3(0.0f))).render(s);
  const std::vector<float> clear = Renderer(cl, ball_behind_a_slab(true, Vec3(0.0f))).render(s);
  const Vec3 sigma(0.8f, 0.0f, 2.0f);
  const std::vector<float> tinted = Renderer(cl, ball_behind_a_slab(true, sigma)).render(s);
  const Camera camera;
  size_t checked = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const Vec3 b = pixel(bare, s.width, x, y), c = pixel(clear, s.width, x, y), t = pixel(tinted, s.width, x, y);
      CAPTURE(x, y, b.x, c.x, t.x);
      // The secondary rays leave each slab face from 1e-4 of the scene off the surface: the
      // ray behind is displaced by that much: values move by ~1e-4, up to 0.5 % on the
      // specular highlight's steep flank.
      CHECK(c.x == Approx(b.x).epsilon(5e-3).margin(1e-3));
      CHECK(c.z == Approx(b.z).epsilon(5e-3).margin(1e-3));
      // Against the image through the clear slab (the same rays): exp(-σ·d), d = 0.2 / |cos θ|
      // (less the two offsets off the faces: 0.2 % of d here, so σ·d to 2e-3 relative).
      const double d = 0.2 / std::fabs(ray_direction(camera, s.width, s.height, x, y).z);
      CHECK(t.x == Approx(c.x * std::exp(-0.8 * d)).epsilon(2e-3).margin(1e-6));
      CHECK(t.y == Approx(c.y).margin(1e-6));
      CHECK(t.z == Approx(c.z * std::exp(-2.0 * d)).epsilon(2e-3).margin(1e-6));
      checked += b.x > 0.2f;
    }
  CHECK(checked > 30);  // the ball is in view, lit
}

// One face of glass, nothing behind it: the refracted ray enters the medium and never
// leaves it (d = ∞). A channel with σ > 0 falls to 0 there, one with σ = 0 keeps the
// background; neither may become 0·∞ = NaN.
TEST_CASE("renderer: a ray that enters an absorbing medium and never leaves it is finite, per channel", "[cl]") {
  Scene scene;
  Material glass = phong_material(Vec3(1.0f), 0.0f, 0.0f, 1.0f);
  glass.kt = MaterialParam::value(1.0f);
  glass.ior = MaterialParam::value(1.0f);
  glass.absorption = MaterialParam::rgb({0.5f, 0.0f, 0.0f});
  scene.materials.push_back(glass);
  MeshObject face = floor_quad(10.0f, 1);
  face.world_from_object = glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(1, 0, 0));  // faces +z
  scene.meshes.push_back(face);
  RenderSettings s;
  s.width = s.height = 8;
  s.background = Vec3(1.0f);
  s.ambient = Vec3(0.0f);
  const std::vector<float> rgb = Renderer(test_cl_context(), scene).render(s);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const Vec3 p = pixel(rgb, s.width, x, y);
      CAPTURE(x, y, p.x, p.y, p.z);
      CHECK(p.x == 0.0f);
      CHECK(p.y == Approx(1.0f));
      CHECK(p.z == Approx(1.0f));
    }
}

TEST_CASE("renderer: past the critical angle, refraction reflects totally (as a mirror would)", "[cl]") {
  // The camera inside a glass block looks up at its top face at about 70° from the normal,
  // beyond η = 1.5's critical angle (41.8°): the face must look exactly like a mirror.
  auto scene_with_top = [](const Material& top) {
    Scene scene;
    scene.materials.push_back(phong_material({0.3f, 0.6f, 0.9f}, 1.0f, 0.0f, 1.0f));  // walls
    scene.materials.push_back(top);
    scene.meshes.push_back(box({-50, -1, -50}, {50, 1, 50}, 1, 2));
    scene.camera.position = {0, -0.5f, 0};
    scene.camera.forward = glm::normalize(Vec3(0, std::cos(glm::radians(70.0f)), -std::sin(glm::radians(70.0f))));
    scene.camera.up = glm::normalize(glm::cross(glm::cross(scene.camera.forward, Vec3(0, 1, 0)), scene.camera.forward));
    scene.camera.fov_y_degrees = 10.0f;
    return scene;
  };
  Material mirror = phong_material(Vec3(1.0f), 0.0f, 0.0f, 1.0f);
  mirror.kr = MaterialParam::value(1.0f);
  RenderSettings s;
  s.width = s.height = 24;
  s.ambient = Vec3(0.5f);
  s.max_depth = 2;
  ClContext& cl = test_cl_context();
  RenderStats glass_stats;
  const std::vector<float> glass = Renderer(cl, scene_with_top(transparent(1.5f, Vec3(0.0f)))).render(s, &glass_stats);
  const std::vector<float> mirrored = Renderer(cl, scene_with_top(mirror)).render(s);
  CHECK(std::memcmp(glass.data(), mirrored.data(), glass.size() * sizeof(float)) == 0);
  CHECK(glass_stats.secondary_rays >= size_t(s.width) * s.height);  // every camera ray reflected
  CHECK(pixel(glass, s.width, 12, 12).x > 0.1f);                    // and saw the lit floor
}

TEST_CASE("renderer: between two mirrors rays stop at the maximum depth", "[cl]") {
  Scene scene;
  Material mirror = phong_material(Vec3(0.5f), 0.5f, 0.0f, 1.0f);
  mirror.kr = MaterialParam::value(0.9f);
  scene.materials.push_back(mirror);
  for (const float z : {-1.0f, 1.0f}) {
    MeshObject q;
    q.mesh.positions = {{-100, -100, z}, {100, -100, z}, {100, 100, z}, {-100, 100, z}};
    q.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    q.triangle_material = {1, 1};
    scene.meshes.push_back(q);
  }
  scene.camera.position = {0, 0, 0};
  scene.camera.fov_y_degrees = 20.0f;
  RenderSettings s;
  s.width = s.height = 16;
  s.ambient = Vec3(1.0f);
  for (const int depth : {0, 1, 3}) {
    s.max_depth = depth;
    RenderStats stats;
    const std::vector<float> rgb = Renderer(test_cl_context(), scene).render(s, &stats);
    CAPTURE(depth);
    CHECK(stats.max_depth_reached == depth);
    CHECK(stats.secondary_rays == size_t(depth) * s.width * s.height);
    // Each bounce adds ambient·kd·C times 0.9^k: the centre pixel is their sum, k = 0 … depth.
    double expect = 0.0;
    for (int k = 0; k <= depth; ++k) expect += 0.25 * std::pow(0.9, k);
    CHECK(pixel(rgb, s.width, 8, 8).x == Approx(expect).margin(1e-5));
  }
}

TEST_CASE("renderer: glossy reflection of a tiny angle is the mirror — wider angles blur, not brighten", "[cl]") {
  auto scene_with_gloss = [](float gloss) {
    Scene scene;
    Material floor = phong_material(Vec3(0.2f), 0.2f, 0.0f, 1.0f);
    floor.kr = MaterialParam::value(0.8f);
    floor.gloss = MaterialParam::value(gloss);
    scene.materials.push_back(floor);
    scene.materials.push_back(phong_material({1.0f, 0.5f, 0.2f}, 1.0f, 0.0f, 1.0f));
    scene.meshes.push_back(floor_quad(50.0f, 1));
    scene.spheres.push_back({"ball", "", Vec3(0, 1, -3), 1.0f, 2});
    scene.camera.position = {0, 1.5f, 3};
    scene.camera.forward = glm::normalize(Vec3(0, -1.5f, -6));
    scene.camera.up = glm::normalize(glm::cross(glm::cross(scene.camera.forward, Vec3(0, 1, 0)), scene.camera.forward));
    return scene;
  };
  RenderSettings s;
  s.width = s.height = 32;
  s.ambient = Vec3(1.0f);
  s.glossy_samples = 8;
  ClContext& cl = test_cl_context();
  const std::vector<float> mirror = Renderer(cl, scene_with_gloss(0.0f)).render(s);
  const std::vector<float> tiny = Renderer(cl, scene_with_gloss(1e-5f)).render(s);
  const std::vector<float> wide = Renderer(cl, scene_with_gloss(glm::radians(20.0f))).render(s);
  double sum_mirror = 0, sum_wide = 0, differ = 0;
  for (size_t i = 0; i < mirror.size(); ++i) {
    CHECK(tiny[i] == Approx(mirror[i]).margin(1e-4));
    sum_mirror += mirror[i];
    sum_wide += wide[i];
    differ += std::fabs(wide[i] - mirror[i]);
  }
  CHECK(differ > 1.0);                                     // the wide cone does blur
  CHECK(sum_wide == Approx(sum_mirror).epsilon(0.1));      // but adds no energy
}

// The glossy cone against its formula. A camera looks at a glossy mirror (no diffuse, no
// highlight) at 45°; along the mirror direction a black ball subtends a half-angle a. The
// glossy rays are uniform in the solid angle of the cone of half-angle g, so the fraction
// that meets the ball is (1 − cos a) / (1 − cos g) when a < g (all of them when a ≥ g), and
// the pixel is the white background times the fraction that misses. Two ball sizes pin the
// distribution (uniform in the angle instead would give a / g); a cone of another angle
// moves both.
TEST_CASE("renderer: the glossy cone's rays are uniform in its solid angle, of the material's half-angle", "[cl]") {
  const double gloss = 0.3;
  auto render_with_ball = [&](double ball_angle, double cone) {
    Scene scene;
    Material mirror = phong_material(Vec3(1.0f), 0.0f, 0.0f, 1.0f);
    mirror.kr = MaterialParam::value(1.0f);
    mirror.gloss = MaterialParam::value(static_cast<float>(cone));
    scene.materials.push_back(mirror);
    scene.materials.push_back(phong_material(Vec3(1.0f), 0.0f, 0.0f, 1.0f));  // black: no light, no ambient
    // A small mirror: rays leave surfaces 1e-4 of the scene's size above them, which moves
    // their origin (and the ball's angular size) by 2e-4 of the ball's distance here.
    scene.meshes.push_back(floor_quad(1.0f, 1));
    const float distance = 10.0f;
    const Vec3 mirror_direction = glm::normalize(Vec3(0.0f, 1.0f, -1.0f));
    scene.spheres.push_back({"ball", "", distance * mirror_direction, distance * static_cast<float>(std::sin(ball_angle)), 2});
    scene.camera.position = {0.0f, 1.0f, 1.0f};
    scene.camera.forward = glm::normalize(Vec3(0.0f, -1.0f, -1.0f));
    scene.camera.up = glm::normalize(Vec3(0.0f, 1.0f, -1.0f));
    scene.camera.fov_y_degrees = 0.5f;  // every pixel sees the mirror at (0, 0, 0), within 0.01
    RenderSettings s;
    s.width = s.height = 4;
    s.samples_per_pixel = 16;
    s.glossy_samples = 256;
    s.max_depth = 1;
    s.background = Vec3(1.0f);
    s.ambient = Vec3(1.0f);
    const std::vector<float> rgb = Renderer(test_cl_context(), scene).render(s);
    double mean = 0.0;
    for (const float x : rgb) mean += x / static_cast<double>(rgb.size());
    return mean;  // 4 × 4 × 16 × 256 = 65,536 glossy rays: a standard error below 0.002
  };
  auto missing = [](double a, double g) { return a >= g ? 0.0 : 1.0 - (1.0 - std::cos(a)) / (1.0 - std::cos(g)); };
  for (const double a : {0.15, 0.25}) {
    CAPTURE(a);
    CHECK(render_with_ball(a, gloss) == Approx(missing(a, gloss)).margin(0.008));  // 0.749, 0.304: 4 σ
  }
  // The rays stay inside the cone: a ball wider than it blocks them all.
  CHECK(render_with_ball(0.32, gloss) == Approx(0.0).margin(1e-6));
}

// render() with first_sample k draws sample k as a frame of N samples draws it: the N
// one-sample images are exactly its parts. Each is resolved on its own (the sum × 2^-24 as a
// float), which is exact while a pixel stays below 1, so their fixed-point sums come back
// exactly and resolve's arithmetic on their total must give the N-sample image bit for bit.
TEST_CASE("renderer: N jittered samples are the mean of the N one-sample images with the same seeds", "[cl]") {
  Scene scene;
  scene.materials.push_back(phong_material({0.8f, 0.6f, 0.4f}, 0.8f, 0.2f, 25.0f));
  scene.spheres.push_back({"ball", "", Vec3(0.0f), 1.0f, 1});
  scene.spheres.push_back({"small", "", Vec3(1.2f, 0.8f, 0.5f), 0.3f, 1});
  Light light;
  light.position = {3, 3, 3};
  scene.lights.push_back(light);
  RenderSettings s;
  s.width = s.height = 24;
  s.seed = 11;
  s.samples_per_pixel = 4;
  Renderer renderer(test_cl_context(), scene);
  const std::vector<float> all = renderer.render(s);
  std::vector<double> sums(all.size(), 0.0);  // integers below 2^53: exact
  s.samples_per_pixel = 1;
  s.jitter = true;  // sample 0 jittered as in the four-sample frame
  for (int k = 0; k < 4; ++k) {
    s.first_sample = k;
    const std::vector<float> one = renderer.render(s);
    for (size_t i = 0; i < one.size(); ++i) {
      REQUIRE(one[i] >= 0.0f);
      REQUIRE(one[i] < 1.0f);  // else the float lost bits of the sum
      sums[i] += static_cast<double>(one[i]) * ZK_FIXED_ONE;
    }
  }
  const float scale = 1.0f / (ZK_FIXED_ONE * 4.0f);  // as resolve.cl computes it
  size_t differ = 0;
  for (size_t i = 0; i < all.size(); ++i) differ += all[i] != static_cast<float>(sums[i]) * scale;
  CHECK(differ == 0);
  size_t edges = 0;  // pixels whose samples disagree: the anti-aliased outline
  s.first_sample = 0;
  s.jitter = false;
  const std::vector<float> centre = renderer.render(s);  // one sample, through the pixel centres
  for (size_t i = 0; i < all.size(); ++i) edges += std::fabs(centre[i] - all[i]) > 0.05f;
  CHECK(edges > 20);
}

namespace {

// Every random stream in one scene: a rectangle light (its samples: soft shadows), a glossy
// floor (the cone's rays), outlines (the pixel jitter), with a sphere placed by an instance
// (moving content) and a refracting ball (depth).
Scene progressive_scene() {
  Scene scene;
  Material floor = phong_material({0.7f, 0.7f, 0.6f}, 0.7f, 0.2f, 20.0f);
  floor.kr = MaterialParam::value(0.4f);
  floor.gloss = MaterialParam::value(0.15f);
  scene.materials.push_back(floor);
  scene.materials.push_back(phong_material({0.9f, 0.3f, 0.2f}, 0.9f, 0.5f, 40.0f));
  Material glass = phong_material(Vec3(1.0f), 0.1f, 0.3f, 60.0f);
  glass.kt = MaterialParam::value(0.8f);
  glass.ior = MaterialParam::value(1.5f);
  scene.materials.push_back(glass);
  scene.meshes.push_back(floor_quad(4.0f, 1));
  scene.spheres.push_back({"ball", "", Vec3(-0.7f, 0.7f, 0.0f), 0.7f, 2});
  scene.spheres.push_back({"glass", "", Vec3(1.0f, 0.5f, 0.6f), 0.5f, 3});
  scene.sub_scenes.push_back({"moving", {}, {{"small", "", Vec3(0.0f), 0.35f, 2}}});
  scene.instances.push_back({"small", 0, glm::translate(glm::mat4(1.0f), glm::vec3(0.4f, 0.35f, 1.4f)), -1});
  Light area;
  area.type = LightType::kRectangle;
  area.position = {0.5f, 3.0f, 0.5f};
  area.edge_u = {1.5f, 0, 0};
  area.edge_v = {0, 0, 1.5f};  // edge_u × edge_v = -y: it lights downwards
  area.samples = 3;
  scene.lights.push_back(area);
  scene.camera.position = {0, 2.5f, 5};
  scene.camera.forward = glm::normalize(Vec3(0, -2.5f, -5));
  scene.camera.up = glm::normalize(glm::cross(glm::cross(scene.camera.forward, Vec3(0, 1, 0)), scene.camera.forward));
  return scene;
}

RenderSettings progressive_settings() {
  RenderSettings s;
  s.width = 40;
  s.height = 30;
  s.seed = 5;
  s.max_depth = 3;
  s.glossy_samples = 4;
  s.ambient = Vec3(0.1f);
  s.background = Vec3(0.2f, 0.3f, 0.4f);
  return s;
}

// Pixel values (floats) that are not equal, compared with == one by one.
size_t count_differing(const std::vector<float>& a, const std::vector<float>& b) {
  REQUIRE(a.size() == b.size());
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) n += !(a[i] == b[i]);
  return n;
}

}  // namespace

TEST_CASE("renderer: progressive frames of 1 and of 2 samples add up to one frame of 4, bit for bit", "[cl]") {
  const Scene scene = progressive_scene();
  RenderSettings s = progressive_settings();
  Renderer renderer(test_cl_context(), scene);
  s.samples_per_pixel = 4;
  const std::vector<float> all = renderer.render(s);
  CHECK(renderer.accumulated_samples() == 0);  // render() is no progressive frame

  for (const int per_frame : {1, 2}) {
    CAPTURE(per_frame);
    renderer.reset_accumulation();
    s.samples_per_pixel = per_frame;
    std::vector<float> image, first;
    for (int f = 0; f < 4 / per_frame; ++f) {
      // As a demo does every frame: the same camera, lights and instances again restart nothing.
      renderer.set_camera(scene.camera);
      renderer.set_lights(scene.lights);
      renderer.set_instances(scene.instances);
      image = renderer.accumulate(s);
      CHECK(renderer.accumulated_samples() == (f + 1) * per_frame);
      if (f == 0) first = image;
    }
    CHECK(count_differing(image, all) == 0);
    // The first frame alone is another image: its samples are not the four's mean.
    CHECK(count_differing(first, all) > all.size() / 4);
  }

  // Frames of different sizes (1 + 3) and another tile size add up the same.
  renderer.reset_accumulation();
  s.samples_per_pixel = 1;
  renderer.accumulate(s);
  s.samples_per_pixel = 3;
  s.tile_size = 8;
  CHECK(count_differing(renderer.accumulate(s), all) == 0);
  CHECK(renderer.accumulated_samples() == 4);
}

TEST_CASE("renderer: progressive refinement starts again when the camera, a light, the instances or a setting change", "[cl]") {
  ClContext& cl = test_cl_context();
  const Scene scene = progressive_scene();
  RenderSettings s = progressive_settings();
  s.samples_per_pixel = 1;
  Renderer renderer(cl, scene);
  // What a restarted frame must be: a fresh renderer's first progressive frame.
  auto fresh = [&](const Scene& changed, const RenderSettings& settings) {
    Renderer r(cl, changed);
    return r.accumulate(settings);
  };
  auto accumulate_three = [&] {
    for (int f = 0; f < 3; ++f) renderer.accumulate(s);
    REQUIRE(renderer.accumulated_samples() == 3);
  };

  SECTION("the camera") {
    accumulate_three();
    Scene moved = scene;
    moved.camera.position.x += 0.01f;
    renderer.set_camera(moved.camera);
    const std::vector<float> image = renderer.accumulate(s);
    CHECK(renderer.accumulated_samples() == 1);
    CHECK(count_differing(image, fresh(moved, s)) == 0);
    renderer.accumulate(s);
    CHECK(renderer.accumulated_samples() == 2);  // and it goes on from there
  }
  SECTION("a light") {
    accumulate_three();
    Scene moved = scene;
    moved.lights[0].color = Vec3(0.9f, 1.0f, 1.0f);
    renderer.set_lights(moved.lights);
    const std::vector<float> image = renderer.accumulate(s);
    CHECK(renderer.accumulated_samples() == 1);
    CHECK(count_differing(image, fresh(moved, s)) == 0);
  }
  SECTION("an instance") {
    accumulate_three();
    Scene moved = scene;
    moved.instances[0].world_from_object = glm::translate(moved.instances[0].world_from_object, glm::vec3(0.0f, 0.01f, 0.0f));
    renderer.set_instances(moved.instances);
    const std::vector<float> image = renderer.accumulate(s);
    CHECK(renderer.accumulated_samples() == 1);
    CHECK(count_differing(image, fresh(moved, s)) == 0);
  }
  SECTION("a setting, but not how many samples a frame draws or the tile size") {
    accumulate_three();
    s.samples_per_pixel = 2;
    s.tile_size = 16;
    renderer.accumulate(s);
    CHECK(renderer.accumulated_samples() == 5);
    RenderSettings changed = s;
    for (int which = 0; which < 6; ++which) {
      CAPTURE(which);
      changed = s;
      switch (which) {
        case 0: changed.seed = 6; break;
        case 1: changed.max_depth = 2; break;
        case 2: changed.glossy_samples = 5; break;
        case 3: changed.ambient = Vec3(0.11f); break;
        case 4: changed.min_weight = 0.01f; break;
        case 5: changed.width = 41; break;
      }
      renderer.accumulate(s);  // back to s (after the previous case: a restart)
      renderer.accumulate(s);
      REQUIRE(renderer.accumulated_samples() > 2);
      const std::vector<float> image = renderer.accumulate(changed);
      CHECK(renderer.accumulated_samples() == 2);
      CHECK(count_differing(image, fresh(scene, changed)) == 0);
    }
  }
  SECTION("render() in between") {
    accumulate_three();
    renderer.render(s);
    CHECK(count_differing(renderer.accumulate(s), fresh(scene, s)) == 0);
    CHECK(renderer.accumulated_samples() == 1);
  }
}

TEST_CASE("renderer: reflected, refracted and shadow queues sorted before tracing give the same image, bit for bit",
          "[cl]") {
  // The progressive scene: an area light's shadow rays, glossy and mirror rays, a glass ball
  // and an instance. Sorting only changes which packet a ray is traced in.
  const Scene scene = progressive_scene();
  RenderSettings s = progressive_settings();
  s.samples_per_pixel = 2;
  Renderer renderer(test_cl_context(), scene);
  RenderStats given_stats, sorted_stats;
  const std::vector<float> given = renderer.render(s, &given_stats);
  renderer.set_ray_order(RayTracer::Order::kSorted);
  const std::vector<float> sorted = renderer.render(s, &sorted_stats);
  CHECK(count_differing(given, sorted) == 0);
  CHECK(given_stats.secondary_rays > 1000);
  CHECK(sorted_stats.secondary_rays == given_stats.secondary_rays);
  CHECK(given_stats.stage_ms[static_cast<int>(Stage::kReorderRays)] == 0.0);
  CHECK(sorted_stats.stage_ms[static_cast<int>(Stage::kReorderRays)] > 0.0);  // the sort ran
}
