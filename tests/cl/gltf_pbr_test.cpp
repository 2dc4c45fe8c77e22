// glTF 2.0 materials rendered: small .gltf quads written here (tests/support/gltf_quad.h), each
// feature's pixels against the shading model (docs/architecture.md, "Shading model")
// evaluated on the host from the texels the test wrote — base colour × metallic-roughness,
// occlusion, emission, a normal map, KHR_texture_transform and alpha BLEND.
#include <catch2/catch.hpp>

#include <cmath>

#include "host/core/image_io.h"
#include "host/render/renderer.h"
#include "host/scene/model.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/gltf_quad.h"
#include "tests/support/render_scenes.h"
#include "tests/support/temp_dir.h"

using namespace zrak;
using namespace zrak::test;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The quadrant (0 top left … 3 bottom right, gltf_quad.h) of image coordinates (s, t), t down,
// wrapped (REPEAT); -1 within 1/8 of a quadrant's edge, where bilinear filtering blends.
int quadrant_at(double s, double t) {
  s -= std::floor(s), t -= std::floor(t);
  const auto inside = [](double c) {
    const double f = std::fmod(c, 0.5);
    return f >= 0.125 + 1e-3 && f <= 0.375 - 1e-3;
  };
  if (!inside(s) || !inside(t)) return -1;
  return (t >= 0.5 ? 2 : 0) + (s >= 0.5 ? 1 : 0);
}

double srgb(uint8_t b) { return srgb_to_linear(b / 255.0f); }

struct Quad {
  Scene scene;
  RenderSettings settings;
};

// The quad of `path` filling a 32 × 32 view from (0, 0, 3), ambient `ambient`, background `bg`.
Quad quad_scene(const std::string& path, const Vec3& ambient, const Vec3& bg) {
  Quad q;
  q.scene.meshes.push_back(load_model(path, q.scene));
  q.scene.camera.position = {0, 0, 3};
  q.scene.camera.fov_y_degrees = 30.0f;
  q.settings.width = q.settings.height = 32;
  q.settings.ambient = ambient;
  q.settings.background = bg;
  return q;
}

// Every pixel whose point lies on the quad: f(pixel, point, glTF uv) returns false where it
// has no expectation; at least `min_checked` are checked.
template <typename F>
void each_pixel(const Quad& q, const std::vector<float>& rgb, size_t min_checked, F f) {
  size_t checked = 0;
  for (int y = 0; y < q.settings.height; ++y)
    for (int x = 0; x < q.settings.width; ++x) {
      const DVec3 o(q.scene.camera.position), d = ray_direction(q.scene.camera, q.settings.width, q.settings.height, x, y);
      const DVec3 p = o + (-o.z / d.z) * d;
      if (std::fabs(p.x) > 0.97 || std::fabs(p.y) > 0.97) continue;
      const double u = (p.x + 1) / 2, v = (1 - p.y) / 2;  // glTF's uv: v down
      DVec3 expect;
      if (!f(p, u, v, expect)) continue;
      const Vec3 got = pixel(rgb, q.settings.width, x, y);
      CAPTURE(x, y, u, v);
      CHECK(got.x == Approx(expect.x).margin(2e-3));
      CHECK(got.y == Approx(expect.y).margin(2e-3));
      CHECK(got.z == Approx(expect.z).margin(2e-3));
      ++checked;
    }
  CHECK(checked >= min_checked);
}

const uint8_t kColours[4][4] = {{230, 40, 40, 255}, {40, 200, 60, 128}, {30, 60, 220, 20}, {250, 250, 120, 200}};

}  // namespace

TEST_CASE("glTF render: base colour times the metallic-roughness texels drive kd and kr per texel", "[cl]") {
  TempDir dir;
  // metallicRoughness: G roughness, B metallic (R unused: 99); metallic 0 … 1 by quadrant.
  const uint8_t mr[4][4] = {{99, 255, 0, 255}, {99, 128, 255, 255}, {99, 40, 128, 255}, {99, 200, 64, 255}};
  const json material = {{"name", "mr"},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {0.9, 0.8, 0.7, 1.0}},
                           {"metallicFactor", 0.8},
                           {"roughnessFactor", 0.6},
                           {"baseColorTexture", {{"index", 0}}},
                           {"metallicRoughnessTexture", {{"index", 1}}}}}};
  const std::string path = write_gltf_quad(dir.path().string(), "mr", material,
                                           {{"base.png", 4, 4, quadrants(kColours)}, {"mr.png", 4, 4, quadrants(mr)}}, false);
  Quad q = quad_scene(path, Vec3(1.0f), {0.2f, 0.4f, 0.6f});
  const std::vector<float> rgb = Renderer(test_cl_context(), q.scene).render(q.settings);
  // No lights: ambient · kd · C, plus kr · the background the (glossy) mirror rays reach.
  const DVec3 factor(0.9, 0.8, 0.7), bg(0.2, 0.4, 0.6);
  each_pixel(q, rgb, 100, [&](const DVec3&, double u, double v, DVec3& expect) {
    const int k = quadrant_at(u, v);
    if (k < 0) return false;
    const double m = 0.8 * mr[k][2] / 255.0;  // linear: a data texture is not sRGB-decoded
    const DVec3 c = factor * DVec3(srgb(kColours[k][0]), srgb(kColours[k][1]), srgb(kColours[k][2]));
    expect = (1 - m) * c + m * bg;
    return true;
  });
}

TEST_CASE("glTF render: the occlusion texture's R, times its strength, scales the ambient term", "[cl]") {
  TempDir dir;
  const uint8_t ao[4][4] = {{255, 0, 0, 255}, {128, 255, 255, 255}, {0, 255, 0, 255}, {64, 9, 9, 255}};
  const json material = {{"name", "ao"},
                         {"pbrMetallicRoughness", {{"baseColorFactor", {0.9, 0.6, 0.3, 1.0}}, {"metallicFactor", 0.0}}},
                         {"occlusionTexture", {{"index", 0}, {"strength", 0.75}}}};
  const std::string path = write_gltf_quad(dir.path().string(), "ao", material, {{"ao.png", 4, 4, quadrants(ao)}}, false);
  Quad q = quad_scene(path, Vec3(0.8f), Vec3(0.0f));
  const std::vector<float> rgb = Renderer(test_cl_context(), q.scene).render(q.settings);
  each_pixel(q, rgb, 100, [&](const DVec3&, double u, double v, DVec3& expect) {
    const int k = quadrant_at(u, v);
    if (k < 0) return false;
    const double occlusion = 1.0 + 0.75 * (ao[k][0] / 255.0 - 1.0);  // glTF: lerp(1, ao, strength)
    expect = 0.8 * occlusion * DVec3(0.9, 0.6, 0.3);
    return true;
  });
}

TEST_CASE("glTF render: emissive factor times texture times KHR_materials_emissive_strength adds to the pixel", "[cl]") {
  TempDir dir;
  const json material = {{"name", "glow"},
                         {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1.0}}, {"metallicFactor", 0.0}}},
                         {"emissiveFactor", {0.5, 0.25, 1.0}},
                         {"emissiveTexture", {{"index", 0}}},
                         {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 2.0}}}}}};
  const std::string path = write_gltf_quad(dir.path().string(), "glow", material, {{"e.png", 4, 4, quadrants(kColours)}},
                                           false, {"KHR_materials_emissive_strength"});
  Quad q = quad_scene(path, Vec3(0.5f), Vec3(0.0f));
  const std::vector<float> rgb = Renderer(test_cl_context(), q.scene).render(q.settings);
  each_pixel(q, rgb, 100, [&](const DVec3&, double u, double v, DVec3& expect) {
    const int k = quadrant_at(u, v);
    if (k < 0) return false;
    const DVec3 e = 2.0 * DVec3(0.5, 0.25, 1.0) * DVec3(srgb(kColours[k][0]), srgb(kColours[k][1]), srgb(kColours[k][2]));
    expect = 0.5 * DVec3(0.5) + e;
    return true;
  });
}

TEST_CASE("glTF render: a normal map tilts the shading normal by its texel, with file and computed tangents", "[cl]") {
  // Every texel the normal (sin 30°, 0, cos 30°) of tangent space, x along +u: the shading
  // normal leans 30° towards +x (less with normalTexture.scale 0.8). A point light at
  // (5, 0, 5) lights the quad; kd = 1, ks = 0 (roughness 1), no ambient.
  const double a = 30.0 * kPi / 180.0;
  const uint8_t r = static_cast<uint8_t>(std::lround((std::sin(a) + 1) / 2 * 255)), g = 128,
                b = static_cast<uint8_t>(std::lround((std::cos(a) + 1) / 2 * 255));
  const uint8_t tilt[4][4] = {{r, g, b, 255}, {r, g, b, 255}, {r, g, b, 255}, {r, g, b, 255}};
  for (const bool file_tangents : {true, false}) {
    TempDir dir;
    const json material = {{"name", "bumpy"},
                           {"pbrMetallicRoughness", {{"baseColorFactor", {0.9, 0.7, 0.5, 1.0}}, {"metallicFactor", 0.0}}},
                           {"normalTexture", {{"index", 0}, {"scale", 0.8}}}};
    const std::string path =
        write_gltf_quad(dir.path().string(), "bumpy", material, {{"n.png", 4, 4, quadrants(tilt)}}, file_tangents);
    Quad q = quad_scene(path, Vec3(0.0f), Vec3(0.0f));
    Light light;
    light.position = {5, 0, 5};
    light.color = Vec3(1.0f);
    q.scene.lights.push_back(light);
    const std::vector<float> rgb = Renderer(test_cl_context(), q.scene).render(q.settings);
    // Tangent frame: t = +x, b = +y (glTF's bitangent = w · n × t, w = 1), n = +z.
    DVec3 c = 2.0 * DVec3(r, g, b) / 255.0 - 1.0;
    c.x *= 0.8, c.y *= 0.8;
    const DVec3 ns = glm::normalize(c);
    CAPTURE(file_tangents);
    each_pixel(q, rgb, 400, [&](const DVec3& p, double, double, DVec3& expect) {
      const DVec3 l = glm::normalize(DVec3(5, 0, 5) - p), v = glm::normalize(DVec3(0, 0, 3) - p);
      expect = phong(ns, v, l, DVec3(1.0), DVec3(0.9, 0.7, 0.5), 0.0, 1.0);
      return true;
    });
  }
}

TEST_CASE("glTF render: KHR_texture_transform's offset, rotation and scale pick the texels they name", "[cl]") {
  struct Transform {
    double ou, ov, rotation, su, sv;
  };
  // The extension's own example ("only the lower left quadrant of the source image, rotated
  // clockwise 90°"), then a general one.
  for (const Transform t : {Transform{0, 1, kPi / 2, 0.5, 0.5}, Transform{0.1, -0.2, 0.3, 1.3, 0.7}}) {
    TempDir dir;
    const json transform = {{"offset", {t.ou, t.ov}}, {"rotation", t.rotation}, {"scale", {t.su, t.sv}}};
    const json material = {{"name", "moved"},
                           {"pbrMetallicRoughness",
                            {{"metallicFactor", 0.0},
                             {"baseColorTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}}}}}};
    const std::string path = write_gltf_quad(dir.path().string(), "moved", material,
                                             {{"c.png", 4, 4, quadrants(kColours)}}, false, {"KHR_texture_transform"});
    Quad q = quad_scene(path, Vec3(1.0f), Vec3(0.0f));
    const std::vector<float> rgb = Renderer(test_cl_context(), q.scene).render(q.settings);
    size_t lower_left = 0, pixels = 0;
    CAPTURE(t.rotation);
    each_pixel(q, rgb, 60, [&](const DVec3&, double u, double v, DVec3& expect) {
      // st = T · R · S · uv, R = [cos sin; -sin cos]: u' = u cos + v sin, v' = -u sin + v cos.
      const double x = u * t.su, y = v * t.sv, cs = std::cos(t.rotation), sn = std::sin(t.rotation);
      const int k = quadrant_at(x * cs + y * sn + t.ou, -x * sn + y * cs + t.ov);
      if (k < 0) return false;
      lower_left += k == 2;
      ++pixels;
      expect = DVec3(srgb(kColours[k][0]), srgb(kColours[k][1]), srgb(kColours[k][2]));
      return true;
    });
    if (t.rotation == kPi / 2) CHECK(lower_left == pixels);
  }
}

TEST_CASE("glTF render: alphaMode BLEND lets 1 - alpha through per texel, unbent", "[cl]") {
  TempDir dir;
  const json material = {{"name", "veil"},
                         {"alphaMode", "BLEND"},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {1.0, 1.0, 1.0, 0.8}}, {"metallicFactor", 0.0}, {"baseColorTexture", {{"index", 0}}}}}};
  const std::string path = write_gltf_quad(dir.path().string(), "veil", material, {{"c.png", 4, 4, quadrants(kColours)}}, false);
  Quad q = quad_scene(path, Vec3(0.5f), {0.3f, 0.6f, 0.9f});
  // A ball behind the quad, seen through it where the straight ray meets it (ior 1).
  Material ball = phong_material({0.2f, 0.9f, 0.4f}, 1.0f, 0.0f, 1.0f);
  q.scene.materials.push_back(ball);
  Sphere sphere;
  sphere.center = {0.2f, -0.1f, -2.0f};
  sphere.radius = 0.9f;
  sphere.material = static_cast<uint32_t>(q.scene.materials.size() - 1);
  q.scene.spheres.push_back(sphere);
  const std::vector<float> rgb = Renderer(test_cl_context(), q.scene).render(q.settings);
  size_t through_ball = 0;
  each_pixel(q, rgb, 100, [&](const DVec3& p, double u, double v, DVec3& expect) {
    const int k = quadrant_at(u, v);
    if (k < 0) return false;
    const DVec3 o(0, 0, 3), d = glm::normalize(p - o);
    const double t = hit_sphere(p, d, DVec3(0.2, -0.1, -2.0), 0.9);
    const DVec3 behind = t > 0 ? 0.5 * DVec3(0.2, 0.9, 0.4) : DVec3(0.3, 0.6, 0.9);
    // Not within a pixel's reach of the ball's outline, where one ray is in and its neighbour out.
    const DVec3 c = DVec3(0.2, -0.1, -2.0) - p;
    const double miss = std::sqrt(std::max(0.0, glm::dot(c, c) - glm::dot(c, d) * glm::dot(c, d)));
    if (std::fabs(miss - 0.9) < 0.08) return false;
    through_ball += t > 0;
    const double kt = 1.0 - 0.8 * kColours[k][3] / 255.0;  // alpha is linear
    expect = 0.5 * DVec3(srgb(kColours[k][0]), srgb(kColours[k][1]), srgb(kColours[k][2])) + kt * behind;
    return true;
  });
  CHECK(through_ball > 30);
}
