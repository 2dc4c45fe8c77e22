// The sphere test against the quadratic solved in double precision.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "host/accel/primitive.h"

using namespace zrak;

namespace {

// Nearest root of |o + t d - c|² = r² in [tmin, tmax], in double; false when there is none.
bool reference(const Sphere3& s, const DVec3& o, const DVec3& d, double tmin, double tmax, double& t) {
  const DVec3 oc = o - DVec3(s.center);
  const double a = glm::dot(d, d), b = glm::dot(oc, d), c = glm::dot(oc, oc) - double(s.radius) * s.radius;
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  const double t0 = (-b - std::sqrt(disc)) / a, t1 = (-b + std::sqrt(disc)) / a;
  if (t0 >= tmin && t0 <= tmax) return t = t0, true;
  if (t1 >= tmin && t1 <= tmax) return t = t1, true;
  return false;
}

}  // namespace

TEST_CASE("sphere test matches the double-precision quadratic", "[accel]") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), u01(0.0f, 1.0f);
  int hits = 0, inside = 0, grazing = 0;
  for (int i = 0; i < 200000; ++i) {
    const Sphere3 s{Vec3(u(rng), u(rng), u(rng)), 0.01f + u01(rng)};
    // Origins near and far, some inside; directions of any length.
    const Vec3 o = s.center + (i % 3 == 0 ? 0.5f * s.radius : 5.0f * s.radius) * Vec3(u(rng), u(rng), u(rng));
    const Vec3 d = (0.1f + 3.0f * u01(rng)) * Vec3(u(rng), u(rng), u(rng));
    const float tmin = i % 5 == 0 ? u01(rng) : 0.0f;
    const DevPrimitive p = make_sphere_primitive(s);
    double t_ref = 0.0;
    const bool ref = reference(s, DVec3(o), DVec3(d), tmin, 1e30, t_ref);
    float t = 0, pu = 1, pv = 1;
    const bool hit = intersect_sphere_primitive(p, o, d, tmin, kInfinity, t, pu, pv);
    // Rays within 1e-4 of tangent may go either way in float; so may roots at tmin.
    const DVec3 oc = DVec3(o) - DVec3(s.center), dn = glm::normalize(DVec3(d));
    const double miss = glm::length(oc - glm::dot(oc, dn) * dn);
    if (std::fabs(miss - s.radius) < 1e-4 * s.radius || (ref && std::fabs(t_ref - tmin) < 1e-5)) {
      ++grazing;
      continue;
    }
    CAPTURE(i, t_ref, t, miss, s.radius);
    REQUIRE(hit == ref);
    if (hit) {
      ++hits;
      inside += glm::length(oc) < s.radius;
      CHECK(std::fabs(t - t_ref) <= 1e-5 * std::max(1.0, std::fabs(t_ref)));
      CHECK(pu == 0.0f);
      CHECK(pv == 0.0f);
    }
  }
  CHECK(hits > 40000);
  CHECK(inside > 10000);  // the far root, from inside
  CHECK(grazing < 500);
}

TEST_CASE("sphere test: exact cases", "[accel]") {
  const DevPrimitive p = make_sphere_primitive({Vec3(0, 0, 0), 1.0f});
  float t, u, v;
  REQUIRE(intersect_primitive(p, {0, 0, 5}, {0, 0, -1}, 0.0f, kInfinity, t, u, v));
  CHECK(t == 4.0f);
  REQUIRE(intersect_primitive(p, {0, 0, 0}, {0, 0, -2}, 0.0f, kInfinity, t, u, v));  // from the centre
  CHECK(t == 0.5f);
  CHECK_FALSE(intersect_primitive(p, {0, 0, 5}, {0, 0, 1}, 0.0f, kInfinity, t, u, v));    // away
  CHECK_FALSE(intersect_primitive(p, {0, 2, 5}, {0, 0, -1}, 0.0f, kInfinity, t, u, v));   // beside
  CHECK_FALSE(intersect_primitive(p, {0, 0, 5}, {0, 0, -1}, 0.0f, 3.5f, t, u, v));        // before tmax
  REQUIRE(intersect_primitive(p, {0, 0, 5}, {0, 0, -1}, 4.5f, kInfinity, t, u, v));       // past the near root
  CHECK(t == 6.0f);
}
