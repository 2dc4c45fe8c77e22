// The view a bare model gets (host/scene/default_view.h): where the camera and the lights
// stand, and that the printed camera, pasted into a scene file, is the same camera.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "host/scene/default_view.h"
#include "host/scene/scene_json.h"
#include "tests/support/temp_dir.h"

using namespace zrak;

namespace {

Bounds3 box(const Vec3& lo, const Vec3& hi) {
  Bounds3 b;
  b.extend(lo);
  b.extend(hi);
  return b;
}

// The unit direction `azimuth` degrees from `front` towards `right` and `elevation` up.
Vec3 expected_direction(const ModelAxes& a, float azimuth, float elevation) {
  const DVec3 front(a.front), up(a.up), right = glm::normalize(glm::cross(up, front));
  const double az = azimuth * M_PI / 180.0, el = elevation * M_PI / 180.0;
  return Vec3(glm::normalize(std::cos(el) * (std::cos(az) * front + std::sin(az) * right) + std::sin(el) * up));
}

}  // namespace

TEST_CASE("Default view: the axes each format is read with", "[scene]") {
  for (const char* file : {"a.glb", "a.GLTF", "a.obj", "a.ply", "a.3ds"}) {
    CAPTURE(file);
    CHECK(model_axes(file).up == Vec3(0, 1, 0));
    CHECK(model_axes(file).front == Vec3(0, 0, 1));
  }
  CHECK(model_axes("jeep1.MS3D").up == Vec3(0, 1, 0));
  CHECK(model_axes("jeep1.MS3D").front == Vec3(0, 0, -1));
}

TEST_CASE("Default view: a three-quarter front camera, a key light left of it and a fill light right of it",
          "[scene]") {
  const Bounds3 b = box(Vec3(-1, 0, -2), Vec3(3, 2, 2));
  const float radius = 0.5f * glm::length(b.extent());
  for (const char* file : {"m.gltf", "m.ms3d"}) {
    CAPTURE(file);
    const ModelAxes axes = model_axes(file);
    Scene scene;
    frame_model(scene, b, axes);
    const Camera& c = scene.camera;
    const Vec3 from = glm::normalize(c.position - b.center());
    const Vec3 want = expected_direction(axes, 30.0f, 20.0f);
    CHECK(glm::length(from - want) < 1e-5f);
    CHECK(glm::length(c.forward + want) < 1e-5f);  // looking at the centre
    // The bounding sphere fills the 45° field of view.
    CHECK(glm::length(c.position - b.center()) == Approx(radius / std::sin(22.5 * M_PI / 180.0)).epsilon(1e-5));
    // Up is the file's up made orthogonal to the view.
    CHECK(std::fabs(glm::dot(c.up, c.forward)) < 1e-6f);
    CHECK(glm::dot(c.up, axes.up) > 0.9f);
    CHECK(glm::length(c.up) == Approx(1.0f));
    // The model's front is towards the camera, its right to the camera's right.
    CHECK(glm::dot(c.forward, axes.front) < -0.5f);
    const Vec3 camera_right = glm::cross(c.forward, c.up);
    REQUIRE(scene.lights.size() == 2);
    const Light& key = scene.lights[0];
    const Light& fill = scene.lights[1];
    CHECK(key.name == "key");
    CHECK(fill.name == "fill");
    CHECK(key.color.x > 2.0f * fill.color.x);
    CHECK(glm::dot(key.position - c.position, camera_right) < 0.0f);   // left of the camera
    CHECK(glm::dot(fill.position - c.position, camera_right) > 0.0f);  // right of it
    CHECK(glm::dot(key.position - b.center(), axes.up) > glm::dot(c.position - b.center(), axes.up));  // above it
    CHECK(glm::length(key.position - b.center()) == Approx(4.0f * radius));
    // Lit from the side the camera sees: both lights in front of the model.
    CHECK(glm::dot(key.position - b.center(), axes.front) > 0.0f);
    CHECK(glm::dot(fill.position - b.center(), axes.front) > 0.0f);
    CHECK(scene.settings.sky);
    CHECK(scene.settings.sky_up == axes.up);
    CHECK(scene.settings.background.x > scene.settings.sky_zenith.x);  // a light horizon, a darker zenith
  }
}

TEST_CASE("Default view: --view's angles move the camera", "[scene]") {
  Scene scene;
  frame_model(scene, box(Vec3(-1), Vec3(1)), ModelAxes{}, ViewAngles{90.0f, 0.0f});
  CHECK(glm::length(scene.camera.forward - Vec3(-1, 0, 0)) < 1e-6f);  // from the model's right (+x)
  frame_model(scene, box(Vec3(-1), Vec3(1)), ModelAxes{}, ViewAngles{0.0f, 90.0f});
  CHECK(glm::length(scene.camera.forward - Vec3(0, -1, 0)) < 1e-6f);  // from straight above
  CHECK(std::fabs(glm::dot(scene.camera.up, scene.camera.forward)) < 1e-6f);
  CHECK(glm::dot(scene.camera.up, Vec3(0, 0, -1)) > 0.99f);  // the front at the bottom of the image
}

TEST_CASE("Default view: the printed camera, pasted into a scene file, is the same camera", "[scene]") {
  Scene framed;
  framed.source = "x.glb";
  frame_model(framed, box(Vec3(-0.3f, 0.1f, -0.2f), Vec3(0.5f, 1.9f, 0.7f)), model_axes("x.glb"), ViewAngles{-40.0f, 35.0f});
  REQUIRE(!framed.default_view.empty());
  zrak::test::TempDir dir;
  std::ofstream(dir.file("s.json")) << "{\"camera\": " << framed.default_view << "}";
  const Scene pasted = load_scene_json(dir.file("s.json"));
  CHECK(glm::length(pasted.camera.position - framed.camera.position) < 1e-5f);
  CHECK(glm::length(pasted.camera.forward - framed.camera.forward) < 1e-5f);
  CHECK(glm::length(pasted.camera.up - framed.camera.up) < 1e-5f);
  CHECK(pasted.camera.fov_y_degrees == framed.camera.fov_y_degrees);
}
