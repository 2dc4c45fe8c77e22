// Wald's projection test against a double-precision reference (Möller–Trumbore in double).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "host/accel/triangle_wald.h"
#include "host/scene/mesh.h"

using namespace zrak;

namespace {

struct RefHit {
  bool hit = false;
  double t = 0, u = 0, v = 0;
};

RefHit reference(const DVec3& a, const DVec3& b, const DVec3& c, const DVec3& o, const DVec3& d) {
  const DVec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
  const double det = glm::dot(e1, p);
  RefHit r;
  if (det == 0.0) return r;
  const DVec3 s = o - a, q = glm::cross(s, e1);
  r.u = glm::dot(s, p) / det;
  r.v = glm::dot(d, q) / det;
  r.t = glm::dot(e2, q) / det;
  r.hit = r.u >= 0 && r.v >= 0 && r.u + r.v <= 1 && r.t >= 0;
  return r;
}

Vec3 random_point(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  return {u(rng), u(rng), u(rng)};
}

}  // namespace

TEST_CASE("Wald's test matches a double-precision reference on random triangles", "[accel]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  int hits = 0, near_edge = 0;
  for (int i = 0; i < 200000; ++i) {
    const Vec3 a = random_point(rng), b = random_point(rng), c = random_point(rng);
    const Vec3 o = 3.0f * random_point(rng);
    // Half the rays aim at a point inside the triangle, half anywhere.
    Vec3 d;
    if (i % 2 == 0) {
      float s = u01(rng), r = u01(rng);
      if (s + r > 1.0f) s = 1.0f - s, r = 1.0f - r;
      d = (a + s * (b - a) + r * (c - a)) - o;
    } else {
      d = random_point(rng);
    }
    const RefHit ref = reference(a, b, c, o, d);
    float t = 0, u = 0, v = 0;
    const bool hit = intersect_tri_accel(make_tri_accel(a, b, c), o, d, 0.0f, kInfinity, t, u, v);
    // Within 1e-5 of an edge the answer may go either way in float.
    const double margin = std::min({ref.u, ref.v, 1.0 - ref.u - ref.v});
    if (std::fabs(margin) < 1e-5) {
      ++near_edge;
      continue;
    }
    // Float error grows as the ray grazes the plane (1 / |cos|) and as the triangle thins
    // (its smallest height against its longest edge): the tolerances scale with both.
    const DVec3 n = glm::normalize(glm::cross(DVec3(b - a), DVec3(c - a)));
    const double cosine = std::fabs(glm::dot(n, glm::normalize(DVec3(d))));
    const double longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
    const double area2 = glm::length(glm::cross(DVec3(b - a), DVec3(c - a)));
    const double thinness = longest * longest / area2;
    const double tol = 2e-6 / std::max(cosine, 1e-9);
    CAPTURE(i, ref.t, ref.u, ref.v, t, u, v, cosine, thinness);
    REQUIRE(hit == ref.hit);
    if (hit) {
      ++hits;
      CHECK(std::fabs(t - ref.t) <= tol * std::max(1.0, std::fabs(ref.t)));
      CHECK(std::fabs(u - ref.u) <= tol * thinness);
      CHECK(std::fabs(v - ref.v) <= tol * thinness);
    }
  }
  CHECK(hits > 90000);
  CHECK(near_edge < 200);
}

TEST_CASE("Wald's test on edges and vertices hits exactly there", "[accel]") {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  const DevPrimitive tri = make_tri_accel(a, b, c);
  const Vec3 d(0, 0, -1);
  // Points on the boundary with coordinates exact in binary: the test must include them.
  const Vec3 points[] = {a, b, c, {0.5f, 0, 0}, {0, 0.5f, 0}, {0.5f, 0.5f, 0}, {0.25f, 0.75f, 0}};
  for (const Vec3& p : points) {
    float t, u, v;
    CAPTURE(p.x, p.y);
    REQUIRE(intersect_tri_accel(tri, p + Vec3(0, 0, 2), d, 0.0f, kInfinity, t, u, v));
    CHECK(t == 2.0f);
    CHECK(u == p.x);
    CHECK(v == p.y);
  }
  // Just outside each edge: no hit.
  const Vec3 outside[] = {{0.5f, -1e-6f, 0}, {-1e-6f, 0.5f, 0}, {0.5f + 1e-6f, 0.5f, 0}};
  for (const Vec3& p : outside) {
    float t, u, v;
    CHECK_FALSE(intersect_tri_accel(tri, p + Vec3(0, 0, 2), d, 0.0f, kInfinity, t, u, v));
  }
}

TEST_CASE("Wald's test: parallel rays, degenerate triangles, the t window", "[accel]") {
  const DevPrimitive tri = make_tri_accel({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  float t, u, v;
  // Parallel to the plane, above it and in it.
  CHECK_FALSE(intersect_tri_accel(tri, {0.2f, 0.2f, 1}, {1, 0, 0}, 0.0f, kInfinity, t, u, v));
  CHECK_FALSE(intersect_tri_accel(tri, {-1, 0.2f, 0}, {1, 0, 0}, 0.0f, kInfinity, t, u, v));
  // Behind the origin, and outside [tmin, tmax] (bounds inclusive).
  CHECK_FALSE(intersect_tri_accel(tri, {0.2f, 0.2f, -1}, {0, 0, -1}, 0.0f, kInfinity, t, u, v));
  CHECK_FALSE(intersect_tri_accel(tri, {0.2f, 0.2f, 1}, {0, 0, -1}, 0.0f, 0.5f, t, u, v));
  CHECK_FALSE(intersect_tri_accel(tri, {0.2f, 0.2f, 1}, {0, 0, -1}, 1.5f, 2.0f, t, u, v));
  CHECK(intersect_tri_accel(tri, {0.2f, 0.2f, 1}, {0, 0, -1}, 1.0f, 1.0f, t, u, v));
  // Degenerate: a line, a point, coincident vertices — never a hit, and flagged k = 3.
  const Vec3 degenerate[][3] = {{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}, {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}},
                                {{0, 0, 0}, {0, 0, 0}, {0, 1, 0}}};
  for (const auto& d : degenerate) {
    const DevPrimitive r = make_tri_accel(d[0], d[1], d[2]);
    CHECK(ZK_AS_U32(r.n.w) == 3u);
    CHECK(is_degenerate(d[0], d[1], d[2]));
    CHECK_FALSE(intersect_tri_accel(r, {0.5f, 0.5f, 5}, {0, 0, -1}, 0.0f, kInfinity, t, u, v));
  }
}
