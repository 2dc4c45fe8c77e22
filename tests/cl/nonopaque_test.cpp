// Surfaces rays pass (kernels/lib/nonopaque.cl): shadows filtered by transmitting slabs
// against kt and exp(-σ·d) worked out on the host, "shadows": "opaque" as the thesis drew
// them, and alpha-MASK cut-outs for camera and shadow rays where the host's evaluation of the
// alpha texture is below the cutoff. The "cl width 1:" rerun runs them on the one-ray path.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "host/render/renderer.h"
#include "host/scene/material.h"
#include "host/scene/scene_file.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/render_scenes.h"

using namespace zrak;
using namespace zrak::test;

namespace {

// The floor point seen through pixel (x, y) by a camera looking straight down.
DVec3 floor_point(const Camera& camera, const RenderSettings& s, int x, int y) {
  const DVec3 o(camera.position), d = ray_direction(camera, s.width, s.height, x, y);
  return o + (-o.y / d.y) * d;
}

// The box lo … hi, its triangles wound so that every geometric normal points out.
MeshObject box(const Vec3& lo, const Vec3& hi, uint32_t material) {
  MeshObject b;
  const Vec3 c = 0.5f * (lo + hi);
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Vec3 q[4];
      for (int k = 0; k < 4; ++k) {
        q[k][axis] = side ? hi[axis] : lo[axis];
        q[k][u] = (k == 1 || k == 2) ? hi[u] : lo[u];
        q[k][v] = (k >= 2) ? hi[v] : lo[v];
      }
      const uint32_t base = static_cast<uint32_t>(b.mesh.positions.size());
      for (const Vec3& p : q) b.mesh.positions.push_back(p);
      const bool out = glm::dot(glm::cross(q[1] - q[0], q[2] - q[0]), q[0] - c) > 0;
      b.mesh.triangles.push_back(out ? glm::uvec3(base, base + 1, base + 2) : glm::uvec3(base, base + 2, base + 1));
      b.mesh.triangles.push_back(out ? glm::uvec3(base, base + 2, base + 3) : glm::uvec3(base, base + 3, base + 2));
      b.triangle_material.insert(b.triangle_material.end(), 2, material);
    }
  return b;
}

// The quad x = x0, -1 <= y <= 4, |z| <= 3, with u = (z + 3) / 6 (v = y / 5): it stands
// between the floor patch the camera sees and the light, out of the camera's view.
MeshObject wall_at(float x0, uint32_t material) {
  MeshObject q;
  q.mesh.positions = {{x0, -1, -3}, {x0, 4, -3}, {x0, 4, 3}, {x0, -1, 3}};
  q.mesh.uvs = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  q.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  q.triangle_material = {material, material};
  return q;
}

const Vec3 kLight(10.0f, 5.0f, 0.0f);

// A white floor (material 1) seen from straight above, lit by a point light low to its +x
// side; no ambient light, so a pixel is N·L where the light gets through, 0 where it is blocked.
Scene lit_floor() {
  Scene scene;
  scene.materials.push_back(phong_material(Vec3(1.0f), 1.0f, 0.0f, 1.0f));
  scene.meshes.push_back(floor_quad(1.0f, 1));
  Light light;
  light.position = kLight;
  scene.lights.push_back(light);
  scene.camera.position = {0, 4, 0.0001f};
  scene.camera.forward = {0, -1, 0};
  scene.camera.up = {0, 0, -1};
  scene.camera.fov_y_degrees = 14.0f;
  return scene;
}

RenderSettings small_frame() {
  RenderSettings s;
  s.width = s.height = 4;
  s.ambient = Vec3(0.0f);
  s.max_depth = 0;
  return s;
}

// Where a floor point's shadow ray starts: a ray epsilon above it, the renderer's
// 1e-4 × half the diagonal of the scene's bounds.
DVec3 shadow_origin(const Scene& scene, const DVec3& p) {
  Bounds3 b;
  for (const MeshObject& m : scene.meshes) b.extend(m.mesh.bounds());
  const float eps = 1e-4f * std::max(1e-6f, 0.5f * glm::length(b.extent()));
  return p + DVec3(0.0, eps, 0.0);
}

// The unit direction from a shadow ray's origin to the light.
DVec3 to_light(const DVec3& o) { return glm::normalize(DVec3(kLight) - o); }

Material glass(float kt, const Vec3& sigma) {
  Material m = phong_material(Vec3(1.0f), 0.0f, 0.0f, 1.0f);
  m.kt = MaterialParam::value(kt);
  m.ior = MaterialParam::value(1.5f);
  m.absorption = MaterialParam::rgb(sigma);
  return m;
}

// Each pixel against `expected(shadow ray origin, N·L)` per channel: within 2 parts in 10^5
// (float arithmetic) plus the sums' fixed-point step.
template <typename F>
void check_pixels(const std::vector<float>& rgb, const Scene& scene, const RenderSettings& s, F expected) {
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const DVec3 o = shadow_origin(scene, floor_point(scene.camera, s, x, y));
      const DVec3 want = expected(o, to_light(o).y);
      const Vec3 got = pixel(rgb, s.width, x, y);
      INFO("pixel " << x << ", " << y << ": (" << got.x << ", " << got.y << ", " << got.z << "), want (" << want.x
                    << ", " << want.y << ", " << want.z << ")");
      for (int c = 0; c < 3; ++c) CHECK(std::fabs(got[c] - want[c]) <= 2e-5 * want[c] + 1e-6);
    }
}

}  // namespace

TEST_CASE("renderer: shadows through transmitting sheets are kt per sheet and opaque as the thesis drew them", "[cl]") {
  ClContext& cl = test_cl_context();
  RenderSettings s = small_frame();
  Scene scene = lit_floor();
  // Unshadowed: N·L exactly as the host works it out.
  check_pixels(Renderer(cl, scene).render(s), scene, s, [](const DVec3&, double ndl) { return DVec3(ndl); });

  scene.materials.push_back(glass(0.5f, Vec3(0.0f)));  // material 2
  scene.meshes.push_back(wall_at(2.0f, 2));
  check_pixels(Renderer(cl, scene).render(s), scene, s, [](const DVec3&, double ndl) { return DVec3(0.5 * ndl); });
  scene.meshes.push_back(wall_at(2.5f, 2));
  check_pixels(Renderer(cl, scene).render(s), scene, s, [](const DVec3&, double ndl) { return DVec3(0.25 * ndl); });
  // A sheet of kt 0.5 and one of kt 0.8: the product.
  scene.materials.push_back(glass(0.8f, Vec3(0.0f)));  // material 3
  scene.meshes.back().triangle_material = {3, 3};
  check_pixels(Renderer(cl, scene).render(s), scene, s, [](const DVec3&, double ndl) { return DVec3(0.4 * ndl); });

  // "shadows": "opaque": the thesis's black shadow, the same renderer switching back and forth.
  Renderer renderer(cl, scene);
  s.shadows = ShadowMode::kOpaque;
  check_pixels(renderer.render(s), scene, s, [](const DVec3&, double) { return DVec3(0.0); });
  s.shadows = ShadowMode::kFiltered;
  check_pixels(renderer.render(s), scene, s, [](const DVec3&, double ndl) { return DVec3(0.4 * ndl); });
}

TEST_CASE("renderer: a shadow through an absorbing slab is kt squared times exp(-sigma d)", "[cl]") {
  // A closed box 2 <= x <= 2.5 of kt 0.6 and σ = (0.4, 1, 2.5): the shadow ray enters it
  // (× kt), runs d = 0.5 / L.x inside (L its unit direction: the box's faces x = const are
  // the ones it crosses) and leaves it (× kt): kt² · exp(-σ·d) per channel.
  ClContext& cl = test_cl_context();
  const RenderSettings s = small_frame();
  Scene scene = lit_floor();
  const Vec3 sigma(0.4f, 1.0f, 2.5f);
  const float kt = 0.6f;
  scene.materials.push_back(glass(kt, sigma));
  scene.meshes.push_back(box({2.0f, -1.0f, -3.0f}, {2.5f, 4.0f, 3.0f}, 2));
  check_pixels(Renderer(cl, scene).render(s), scene, s, [&](const DVec3& p, double ndl) {
    const double d = 0.5 / to_light(p).x;
    return DVec3(ndl * kt * kt) * glm::exp(-DVec3(sigma) * d);
  });
  // The light inside the box: the ray enters and ends there, absorbed from the face x = 2
  // to the light at distance |light - p| (1 - 1e-4: a shadow ray stops short of its light).
  Scene inside = lit_floor();
  inside.materials.push_back(glass(kt, sigma));
  inside.meshes.push_back(box({2.0f, -1.0f, -3.0f}, {12.0f, 8.0f, 3.0f}, 2));
  check_pixels(Renderer(cl, inside).render(s), inside, s, [&](const DVec3& p, double ndl) {
    const DVec3 l = DVec3(kLight) - p;
    const double d = glm::length(l) * (1.0 - 1e-4) - (2.0 - p.x) / to_light(p).x;  // p: the ray's origin
    return DVec3(ndl * kt) * glm::exp(-DVec3(sigma) * d);
  });
}

namespace {

// A greyscale texture 256 × 1: 0 on its left half, 1 on its right, clamped: alpha is exactly
// 0 or 1 but for u within 1/256 of 1/2.
Texture half_alpha() {
  Texture t;
  t.path = "half cut-out";
  t.width = 256;
  t.height = 1;
  t.channels = 1;
  for (int i = 0; i < 256; ++i) t.texels.push_back(i < 128 ? 0.0f : 1.0f);
  t.wrap = TextureWrap::kClamp;
  return t;
}

Material mask_material(const Vec3& color) {
  Material m = phong_material(color, 1.0f, 0.0f, 1.0f);
  m.alpha = MaterialParam::value(1.0f);
  m.alpha.texture = 0;
  m.alpha_mode = AlphaMode::kMask;
  m.alpha_cutoff = 0.5f;
  return m;
}

}  // namespace

TEST_CASE("renderer: an alpha-MASK cut-out shows what is behind it and lets light through", "[cl]") {
  ClContext& cl = test_cl_context();
  const Texture alpha = half_alpha();
  const auto host_alpha = [&](const Material& m, const Vec2& uv) { return evaluate_scalar(m.alpha, {alpha}, uv); };

  SECTION("camera rays") {
    // A red quad at y = 2, |x|, |z| <= 1, u = (x + 1) / 2, filling the view of a camera
    // straight above; behind it only the background, lit from above.
    Scene scene;
    scene.textures.push_back(alpha);
    scene.materials.push_back(mask_material({1.0f, 0.2f, 0.1f}));  // material 1
    MeshObject q;
    q.mesh.positions = {{-1, 2, -1}, {1, 2, -1}, {1, 2, 1}, {-1, 2, 1}};
    q.mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    q.mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
    q.triangle_material = {1, 1};
    scene.meshes.push_back(q);
    // Under it a grey floor: the hole shows it, lit through the hole too.
    scene.materials.push_back(phong_material(Vec3(0.5f), 1.0f, 0.0f, 1.0f));  // material 2
    scene.meshes.push_back(floor_quad(0.2f, 2));
    Light light;
    light.position = {0, 10, 0};
    scene.lights.push_back(light);
    scene.camera.position = {0, 4, 0.0001f};
    scene.camera.forward = {0, -1, 0};
    scene.camera.up = {0, 0, -1};
    scene.camera.fov_y_degrees = 40.0f;
    RenderSettings s;
    s.width = s.height = 8;
    s.ambient = Vec3(0.0f);
    s.background = {0.1f, 0.3f, 0.7f};
    s.max_depth = 0;
    const std::vector<float> rgb = Renderer(cl, scene).render(s);
    int holes = 0, covered = 0, floor = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const DVec3 o(scene.camera.position), d = ray_direction(scene.camera, s.width, s.height, x, y);
        const DVec3 at = o + ((2.0 - o.y) / d.y) * d;
        const float a = host_alpha(scene.materials[1], Vec2(static_cast<float>((at.x + 1) / 2), static_cast<float>((at.z + 1) / 2)));
        const DVec3 f = o + (-o.y / d.y) * d;
        const bool on_floor = std::fabs(f.x) <= 0.2 && std::fabs(f.z) <= 0.2;
        const Vec3 got = pixel(rgb, s.width, x, y);
        INFO("pixel " << x << ", " << y << " alpha " << a << ": (" << got.x << ", " << got.y << ", " << got.z << ")");
        REQUIRE((a == 0.0f || a == 1.0f));
        const DVec3 l = glm::normalize(DVec3(0, 10, 0) - (a < 0.5f ? f : at));
        if (a >= 0.5f) {  // the quad, lit from above: C · N·L
          ++covered;
          CHECK(got.x == Approx(1.0 * l.y).epsilon(1e-5));
          CHECK(got.y == Approx(0.2 * l.y).epsilon(1e-5));
        } else if (on_floor) {  // the floor through the hole, lit through it too
          ++floor;
          CHECK(got.x == Approx(0.5 * l.y).epsilon(1e-5));
          CHECK(got.z == Approx(0.5 * l.y).epsilon(1e-5));
        } else {
          ++holes;
          for (int c = 0; c < 3; ++c) CHECK(got[c] == Approx(s.background[c]).margin(1e-6));
        }
      }
    CHECK(holes > 8);
    CHECK(covered == 32);
    CHECK(floor > 0);
  }

  SECTION("shadow rays") {
    // The lit floor with a MASK wall between it and the light: u = (z + 3) / 6 at the wall, so
    // floor points whose shadow ray crosses it at z < 0 see the light through the cut-out.
    Scene scene = lit_floor();
    scene.textures.push_back(alpha);
    scene.materials.push_back(mask_material(Vec3(1.0f)));  // material 2
    scene.meshes.push_back(wall_at(2.0f, 2));
    RenderSettings s = small_frame();
    for (const ShadowMode mode : {ShadowMode::kFiltered, ShadowMode::kOpaque}) {
      s.shadows = mode;  // cut-outs are no surface in either mode
      int lit = 0;
      check_pixels(Renderer(cl, scene).render(s), scene, s, [&](const DVec3& p, double ndl) {
        const DVec3 l = to_light(p);
        const double z = p.z + l.z * (2.0 - p.x) / l.x;  // where the shadow ray crosses x = 2
        const float a = host_alpha(scene.materials[2], Vec2(static_cast<float>((z + 3) / 6), 0.5f));
        REQUIRE((a == 0.0f || a == 1.0f));
        lit += a < 0.5f;
        return DVec3(a < 0.5f ? ndl : 0.0);
      });
      CHECK(lit == 8);
    }
  }
}

TEST_CASE("renderer: glass shadows and cut-outs are the same image bit for bit at packet widths 1 and 16", "[cl]") {
  // The packets trace their lanes past cut-outs and through glass together; the one-ray path
  // one lane at a time: the same hits in the same order, so the same image.
  const Scene scene = load_scene(std::string(ZRAK_SOURCE_DIR) + "/scenes/glass_shadow/glass_shadow.json");
  RenderSettings s = scene.settings;
  s.width = 40, s.height = 30;
  s.samples_per_pixel = 1;
  for (const ShadowMode mode : {ShadowMode::kFiltered, ShadowMode::kOpaque}) {
    s.shadows = mode;
    const std::vector<float> one = Renderer(test_cl_context(), scene, 1).render(s);
    const std::vector<float> packets = Renderer(test_cl_context(), scene, 16).render(s);
    CHECK(one == packets);
  }
}
