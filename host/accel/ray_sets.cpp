#include "host/accel/ray_sets.h"

#include <cmath>

#include "host/accel/triangle_wald.h"

namespace zrak {
namespace {

uint32_t pcg_hash(uint32_t v) {
  const uint32_t state = v * 747796405u + 2891336453u;
  const uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

float half_diagonal(const Bounds3& b) { return 0.5f * glm::length(b.extent()); }

Vec3 hit_point(const DevRay& r, const DevHit& h) { return ray_org(r) + h.t * ray_dir(r); }

}  // namespace

float hash_to_unit(uint32_t a, uint32_t b) {
  return static_cast<float>(pcg_hash(a ^ pcg_hash(b)) >> 8) * (1.0f / 16777216.0f);
}

PinholeCamera pinhole_from(const Camera& camera, int width, int height) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.eye = camera.position;
  c.forward = glm::normalize(camera.forward);
  const float tan_half = std::tan(0.5f * glm::radians(camera.fov_y_degrees));
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  c.right = glm::normalize(glm::cross(c.forward, camera.up)) * tan_half * aspect;
  c.up = glm::normalize(glm::cross(c.right, c.forward)) * tan_half;
  return c;
}

PinholeCamera frame_bounds(const Bounds3& bounds, int width, int height) {
  return pinhole_from(camera_framing(bounds, Vec3(0.0f, -0.25f, -1.0f)), width, height);
}

std::vector<DevRay> primary_rays(const PinholeCamera& c, std::vector<uint32_t>* pixels) {
  constexpr int kTile = 4;
  std::vector<DevRay> rays;
  rays.reserve(static_cast<size_t>(c.width) * c.height);
  if (pixels) pixels->clear();
  for (int ty = 0; ty < c.height; ty += kTile)
    for (int tx = 0; tx < c.width; tx += kTile)
      for (int y = ty; y < std::min(ty + kTile, c.height); ++y)
        for (int x = tx; x < std::min(tx + kTile, c.width); ++x) {
          const float sx = (2.0f * (x + 0.5f) / c.width) - 1.0f;
          const float sy = 1.0f - (2.0f * (y + 0.5f) / c.height);
          const Vec3 d = glm::normalize(c.forward + sx * c.right + sy * c.up);
          rays.push_back(make_ray(c.eye, d, 0.0f, kInfinity));
          if (pixels) pixels->push_back(static_cast<uint32_t>(y) * c.width + x);
        }
  return rays;
}

Vec3 bench_light_position(const Bounds3& b) { return b.center() + Vec3(0.3f, 1.5f, 0.2f) * half_diagonal(b); }

Vec3 facing_normal(const Mesh& mesh, uint32_t id, const Vec3& dir) {
  const Vec3 n = glm::normalize(glm::cross(mesh.vertex(id, 1) - mesh.vertex(id, 0), mesh.vertex(id, 2) - mesh.vertex(id, 0)));
  return glm::dot(n, dir) > 0.0f ? -n : n;
}

std::vector<DevRay> shadow_rays(const Mesh& mesh, const std::vector<DevRay>& primary, const std::vector<DevHit>& hits,
                                const Vec3& light, std::vector<uint32_t>* origin_pixel) {
  const float lift = 1e-4f * half_diagonal(mesh.bounds());
  std::vector<DevRay> out;
  if (origin_pixel) origin_pixel->clear();
  for (size_t i = 0; i < hits.size(); ++i) {
    if (hits[i].id == ZK_MISS) continue;
    const Vec3 p = hit_point(primary[i], hits[i]);
    Vec3 n = facing_normal(mesh, hits[i].id, ray_dir(primary[i]));
    if (glm::dot(n, light - p) < 0.0f) n = -n;
    const Vec3 o = p + lift * n;
    out.push_back(make_ray(o, light - o, 0.0f, 1.0f));
    if (origin_pixel) origin_pixel->push_back(static_cast<uint32_t>(i));
  }
  return out;
}

std::vector<DevRay> incoherent_rays(const Mesh& mesh, const std::vector<DevRay>& primary,
                                    const std::vector<DevHit>& hits) {
  const float lift = 1e-4f * half_diagonal(mesh.bounds());
  std::vector<DevRay> out;
  for (size_t i = 0; i < hits.size(); ++i) {
    if (hits[i].id == ZK_MISS) continue;
    const Vec3 p = hit_point(primary[i], hits[i]);
    const Vec3 n = facing_normal(mesh, hits[i].id, ray_dir(primary[i]));
    // Cosine-weighted direction in the frame (t, b, n) (Malley's method).
    const float u1 = hash_to_unit(static_cast<uint32_t>(i), 0x1234567u);
    const float u2 = hash_to_unit(static_cast<uint32_t>(i), 0x89abcdefu);
    const float r = std::sqrt(u1), phi = 6.28318530718f * u2;
    const Vec3 t = glm::normalize(std::fabs(n.x) > 0.5f ? glm::cross(n, Vec3(0, 1, 0)) : glm::cross(n, Vec3(1, 0, 0)));
    const Vec3 b = glm::cross(n, t);
    const Vec3 d = r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(std::max(0.0f, 1.0f - u1)) * n;
    out.push_back(make_ray(p + lift * n, d, 0.0f, kInfinity));
  }
  return out;
}

}  // namespace zrak
