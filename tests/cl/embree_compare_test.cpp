// zrak's device traversal (RayTracer) against Embree 3 on real scanned meshes: the same
// rays through both, closest hits and any-hit occlusion. Built only with Embree.
#ifdef ZRAK_HAVE_EMBREE

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "host/accel/embree_reference.h"
#include "host/accel/kdtree.h"
#include "host/accel/triangle_wald.h"
#include "host/accel/ray_sets.h"
#include "host/render/ray_tracer.h"
#include "host/scene/mesh.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/test_meshes.h"

using namespace zrak;

namespace {

constexpr int kImageSize = 1024;         // primary rays: 1024 x 1024
constexpr size_t kRandomRays = 1u << 19;  // plus these, from test::random_rays
// Hit distances agree within 1e-4 relative, distances under the mesh's radius counting as
// the radius: a ray starting on the surface has a tiny t, and float error there is ~1e-7 of
// the coordinates, not of t.
constexpr double kRelativeT = 1e-4;

// At least 99.99% of `total` agree: at most one in ten thousand differs.
bool agrees(size_t differ, size_t total) { return differ * 10000 <= total; }

struct ClosestAgreement {
  size_t rays = 0;
  size_t hit_miss_differ = 0;  // one engine hit something, the other nothing
  size_t both_hit = 0;
  size_t t_differ = 0;         // both hit, distances more than kRelativeT apart (see above)
  size_t id_differ = 0;        // both hit, another triangle (ties on shared edges; not checked)
  size_t uv_differ = 0;        // the same triangle, its barycentrics name points too far apart
  double max_rel_t = 0.0;      // over the rays both hit
  double max_rel_uv = 0.0;     // over the rays that hit the same triangle (see below)
};

// The point a hit's barycentrics (u, v) name on its triangle.
DVec3 barycentric_point(const Mesh& mesh, const DevHit& h) {
  const DVec3 a(mesh.vertex(h.id, 0)), b(mesh.vertex(h.id, 1)), c(mesh.vertex(h.id, 2));
  return (1.0 - h.u - h.v) * a + static_cast<double>(h.u) * b + static_cast<double>(h.v) * c;
}

// `radius`: half the mesh's bounds diagonal. On the same triangle the barycentrics of both
// engines must name the same point, within the tolerance of t: where a grazing ray's t is
// uncertain, so is the point, and on a small triangle a small shift is a large change of
// (u, v); Möller-Trumbore (Embree) and Wald's projection (zrak) round differently.
ClosestAgreement compare_closest(const Mesh& mesh, const std::vector<DevRay>& rays, const std::vector<DevHit>& a,
                                 const std::vector<DevHit>& b, double radius) {
  ClosestAgreement g;
  g.rays = a.size();
  for (size_t i = 0; i < a.size(); ++i) {
    const bool hit_a = a[i].id != ZK_MISS, hit_b = b[i].id != ZK_MISS;
    if (hit_a != hit_b) {
      ++g.hit_miss_differ;
      continue;
    }
    if (!hit_a) continue;
    ++g.both_hit;
    const double length = glm::length(ray_dir(rays[i]));
    const double distance = std::fabs(static_cast<double>(b[i].t)) * length;
    const double rel = std::fabs(static_cast<double>(a[i].t) - b[i].t) * length / std::max(distance, radius);
    g.max_rel_t = std::max(g.max_rel_t, rel);
    g.t_differ += rel > kRelativeT ? 1 : 0;
    g.id_differ += a[i].id != b[i].id ? 1 : 0;
    if (a[i].id == b[i].id) {
      const double rel_uv = glm::length(barycentric_point(mesh, a[i]) - barycentric_point(mesh, b[i])) /
                            std::max(distance, radius);
      g.max_rel_uv = std::max(g.max_rel_uv, rel_uv);
      g.uv_differ += rel_uv > kRelativeT ? 1 : 0;
    }
  }
  return g;
}

struct OccludedAgreement {
  size_t rays = 0, differ = 0, occluded = 0;  // `occluded`: by the second (reference) answer
};

OccludedAgreement compare_occluded(const std::vector<zk_u32>& a, const std::vector<zk_u32>& b) {
  OccludedAgreement g;
  g.rays = a.size();
  for (size_t i = 0; i < a.size(); ++i) {
    g.differ += (a[i] != 0) != (b[i] != 0) ? 1 : 0;
    g.occluded += b[i] != 0 ? 1 : 0;
  }
  return g;
}

void check_closest(const std::string& what, const Mesh& mesh, const std::vector<DevRay>& rays,
                   const std::vector<DevHit>& tested, const std::vector<DevHit>& reference) {
  REQUIRE(tested.size() == rays.size());
  REQUIRE(reference.size() == rays.size());
  const double radius = 0.5 * glm::length(mesh.bounds().extent());
  const ClosestAgreement g = compare_closest(mesh, rays, tested, reference, radius);
  CAPTURE(what, g.rays, g.hit_miss_differ, g.both_hit, g.t_differ, g.id_differ, g.uv_differ, g.max_rel_t,
          g.max_rel_uv);
  CHECK(agrees(g.hit_miss_differ, g.rays));
  CHECK(agrees(g.t_differ, g.both_hit));
  CHECK(agrees(g.uv_differ, g.both_hit - g.id_differ));
  CHECK(g.both_hit * 10 >= g.rays);  // enough hits for the comparison to mean something
}

void check_occluded(const std::string& what, const std::vector<zk_u32>& tested, const std::vector<zk_u32>& reference) {
  REQUIRE(tested.size() == reference.size());
  const OccludedAgreement g = compare_occluded(tested, reference);
  CAPTURE(what, g.rays, g.differ, g.occluded);
  CHECK(agrees(g.differ, g.rays));
  CHECK(g.occluded * 20 >= g.rays);  // both answers well represented
  CHECK((g.rays - g.occluded) * 20 >= g.rays);
}

// Primary rays of a 1024 x 1024 camera framing the mesh, then test::random_rays (around the
// mesh in all directions, aimed at random triangle points, starting inside, [tmin, tmax]
// windows).
std::vector<DevRay> closest_rays(const Mesh& mesh, uint32_t seed) {
  std::vector<DevRay> rays = primary_rays(frame_bounds(mesh.bounds(), kImageSize, kImageSize));
  const std::vector<DevRay> random = test::random_rays(mesh, kRandomRays, seed);
  rays.insert(rays.end(), random.begin(), random.end());
  return rays;
}

// Shadow rays: from each primary hit to the bench's point light, and from random points
// to random points on the mesh, stopping just short of them (test::random_rays aims every
// fourth ray, from index 1, with t = 1 at the target).
std::vector<DevRay> occlusion_rays(const Mesh& mesh, const std::vector<DevRay>& primary,
                                   const std::vector<DevHit>& primary_hits, uint32_t seed) {
  std::vector<DevRay> rays = shadow_rays(mesh, primary, primary_hits, bench_light_position(mesh.bounds()));
  const std::vector<DevRay> random = test::random_rays(mesh, kRandomRays, seed);
  for (size_t i = 1; i < random.size(); i += 4)
    rays.push_back(make_ray(ray_org(random[i]), ray_dir(random[i]), 0.0f, 0.999f));
  return rays;
}

void compare_with_embree(const std::string& path) {
  CAPTURE(path);
  const Mesh mesh = load_mesh(path);
  const KdTree tree = build_kdtree(mesh);
  RayTracer tracer(test_cl_context(), mesh, tree);
  const EmbreeScene embree(mesh);

  // Closest hits.
  const std::vector<DevRay> rays = closest_rays(mesh, 20240611u);
  REQUIRE(rays.size() >= 1000000);
  const std::vector<DevHit> zrak_hits = tracer.closest(rays);
  const std::vector<DevHit> embree_hits = embree.closest1(rays);
  check_closest("zrak vs embree-1, closest", mesh, rays, zrak_hits, embree_hits);
  check_closest("embree-16 vs embree-1, closest", mesh, rays, embree.closest16(rays), embree_hits);

  // Any hit, on shadow rays.
  const size_t primary_count = static_cast<size_t>(kImageSize) * kImageSize;
  const std::vector<DevRay> primary(rays.begin(), rays.begin() + primary_count);
  const std::vector<DevHit> primary_hits(zrak_hits.begin(), zrak_hits.begin() + primary_count);
  const std::vector<DevRay> shadow = occlusion_rays(mesh, primary, primary_hits, 20240612u);
  const std::vector<zk_u32> embree_occluded = embree.occluded1(shadow);
  check_occluded("zrak vs embree-1, occluded", tracer.occluded(shadow), embree_occluded);
  check_occluded("embree-16 vs embree-1, occluded", embree.occluded16(shadow), embree_occluded);
}

}  // namespace

TEST_CASE("zrak's closest-hit and occlusion queries agree with Embree on the bunny", "[cl][embree]") {
  compare_with_embree(test::bunny_path());
}

TEST_CASE("zrak's closest-hit and occlusion queries agree with Embree on the dragon", "[cl][embree]") {
  compare_with_embree(test::data_path("dragon/dragon_vrip_res2.ply"));
}

#endif  // ZRAK_HAVE_EMBREE
