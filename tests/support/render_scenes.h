// What the renderer tests share: the camera ray through a pixel's centre as
// generate_camera_rays makes it, the Phong term in double precision (docs/architecture.md,
// "Shading model"), and small scenes.
#pragma once

#include <cmath>
#include <vector>

#include "host/accel/ray_sets.h"
#include "host/scene/scene.h"

namespace zrak::test {

// The direction of the camera ray through pixel (x, y)'s centre.
inline DVec3 ray_direction(const Camera& camera, int w, int h, int x, int y) {
  const PinholeCamera c = pinhole_from(camera, w, h);
  const double sx = 2.0 * (x + 0.5) / w - 1.0, sy = 1.0 - 2.0 * (y + 0.5) / h;
  return glm::normalize(DVec3(c.forward) + sx * DVec3(c.right) + sy * DVec3(c.up));
}

inline Vec3 pixel(const std::vector<float>& rgb, int w, int x, int y) {
  const float* p = &rgb[3 * (static_cast<size_t>(y) * w + x)];
  return {p[0], p[1], p[2]};
}

// The shading model (docs/architecture.md, "Shading model") without reflection or refraction:
// vis·E·(kd·C·max(0, N·L) + ks·max(0, R·V)^n).
inline DVec3 phong(const DVec3& n, const DVec3& v, const DVec3& l, const DVec3& e, const DVec3& kd_c, double ks,
                   double shine) {
  const double ndl = glm::dot(n, l);
  if (ndl <= 0.0) return DVec3(0.0);
  const DVec3 r = 2.0 * ndl * n - l;
  const double rdv = glm::dot(r, v);
  return e * (kd_c * ndl + DVec3(rdv > 0.0 ? ks * std::pow(rdv, shine) : 0.0));
}

// Nearest root of the ray o + t·d (d unit) with the sphere, or -1.
inline double hit_sphere(const DVec3& o, const DVec3& d, const DVec3& c, double r) {
  const DVec3 oc = o - c;
  const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - r * r);
  if (disc < 0.0) return -1.0;
  const double t = -b - std::sqrt(disc);
  return t > 0.0 ? t : -b + std::sqrt(disc);
}

inline Material phong_material(const Vec3& color, float kd, float ks, float shininess) {
  Material m;
  m.color = MaterialParam::rgb(color);
  m.kd = MaterialParam::value(kd);
  m.ks = MaterialParam::value(ks);
  m.shininess = MaterialParam::value(shininess);
  return m;
}

// The square |x|, |z| <= half at y = 0, facing +y.
inline MeshObject floor_quad(float half, uint32_t material) {
  MeshObject q;
  q.mesh.positions = {{-half, 0, -half}, {half, 0, -half}, {half, 0, half}, {-half, 0, half}};
  q.mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
  q.triangle_material = {material, material};
  return q;
}

}  // namespace zrak::test
