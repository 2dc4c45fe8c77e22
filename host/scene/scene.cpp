#include "host/scene/scene.h"

#include <algorithm>
#include <cmath>

namespace zrak {

Camera camera_framing(const Bounds3& bounds, const Vec3& forward, float fov_y_degrees) {
  Camera c;
  c.fov_y_degrees = fov_y_degrees;
  c.forward = glm::normalize(forward);
  // up: world +y made orthogonal to forward (+z when looking straight up or down)
  const Vec3 world_up = std::fabs(c.forward.y) > 0.999f ? Vec3(0.0f, 0.0f, 1.0f) : Vec3(0.0f, 1.0f, 0.0f);
  c.up = glm::normalize(world_up - glm::dot(world_up, c.forward) * c.forward);
  if (bounds.empty()) return c;
  const float radius = std::max(0.5f * glm::length(bounds.extent()), 1e-6f);
  c.position = bounds.center() - c.forward * (radius / std::sin(0.5f * glm::radians(fov_y_degrees)));
  return c;
}

}  // namespace zrak
