#include "host/scene/default_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "host/core/file_io.h"

namespace zrak {
namespace {

// The key light's E, and the fill's: together a surface facing both gets 1.1, one facing the
// key 0.85; the fill keeps the side the key does not reach readable.
constexpr float kKey = 0.85f, kFill = 0.3f;
constexpr float kAmbient = 0.08f;
// The sky: a light grey horizon to a slightly blue zenith, dim enough that a mirror reflects it
// as a surrounding and not as a light.
const Vec3 kHorizon(0.62f, 0.64f, 0.66f), kZenith(0.30f, 0.36f, 0.45f);

// A unit direction `azimuth` degrees from `front` towards `right` and `elevation` degrees up.
Vec3 direction(const ModelAxes& a, const Vec3& right, float azimuth, float elevation) {
  const float az = glm::radians(azimuth), el = glm::radians(elevation);
  return glm::normalize(std::cos(el) * (std::cos(az) * a.front + std::sin(az) * right) + std::sin(el) * a.up);
}

std::string vec(const Vec3& v) {
  char buf[128];
  const auto clean = [](float x) { return std::fabs(x) < 5e-7f ? 0.0f : x; };
  std::snprintf(buf, sizeof buf, "[%.6g, %.6g, %.6g]", clean(v.x), clean(v.y), clean(v.z));
  return buf;
}

}  // namespace

ModelAxes model_axes(const std::string& path) {
  ModelAxes a;
  if (lower_extension(path) == ".ms3d") a.front = Vec3(0.0f, 0.0f, -1.0f);
  return a;
}

void frame_model(Scene& scene, const Bounds3& bounds, const ModelAxes& axes, const ViewAngles& angles) {
  const Vec3 right = glm::normalize(glm::cross(axes.up, axes.front));
  // The camera looks back along the direction it stands in.
  const Vec3 from = direction(axes, right, angles.azimuth, angles.elevation);
  scene.camera = camera_framing(bounds, -from, scene.camera.fov_y_degrees);
  // camera_framing keeps world +y up; the file's up axis decides here.
  const Vec3 f = scene.camera.forward;
  // Straight above (or below): the image's up is the way the camera came from, -front.
  const Vec3 up = std::fabs(glm::dot(axes.up, f)) > 0.999f ? -axes.front * glm::sign(glm::dot(axes.up, -f)) : axes.up;
  scene.camera.up = glm::normalize(up - glm::dot(up, f) * f);

  const float radius = std::max(0.5f * glm::length(bounds.extent()), 1e-6f);
  const Vec3 centre = bounds.empty() ? Vec3(0.0f) : bounds.center();
  scene.lights.clear();
  Light key;
  key.name = "key";
  key.color = Vec3(kKey);
  key.position = centre + 4.0f * radius * direction(axes, right, angles.azimuth - 45.0f, angles.elevation + 30.0f);
  Light fill;
  fill.name = "fill";
  fill.color = Vec3(kFill);
  fill.position = centre + 4.0f * radius * direction(axes, right, angles.azimuth + 50.0f, angles.elevation - 10.0f);
  scene.lights.push_back(key);
  scene.lights.push_back(fill);

  scene.settings.ambient = Vec3(kAmbient);
  scene.settings.background = kHorizon;
  scene.settings.sky = true;
  scene.settings.sky_zenith = kZenith;
  scene.settings.sky_up = axes.up;
  scene.default_view = camera_json(scene.camera, centre);
}

std::string camera_json(const Camera& c, const Vec3& look_at) {
  char fov[32];
  std::snprintf(fov, sizeof fov, "%.6g", c.fov_y_degrees);
  return "{\"position\": " + vec(c.position) + ", \"look_at\": " + vec(look_at) + ", \"up\": " + vec(c.up) +
         ", \"fov\": " + fov + "}";
}

}  // namespace zrak
