// Device traversal (intersect_closest, intersect_any) against brute force on the host.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "host/accel/kdtree.h"
#include "host/accel/ray_sets.h"
#include "host/device/flatten.h"
#include "host/render/ray_tracer.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/test_meshes.h"

using namespace zrak;

namespace {

// Every traversal the device has: one ray per work item (GPUs) and SIMD packets (CPUs).
void check_against_brute_force(const char* name, const Mesh& mesh, const std::vector<DevRay>& rays,
                               const std::vector<Sphere3>& spheres = {}) {
  ClContext& cl = test_cl_context();
  const KdTree tree = build_kdtree(mesh, spheres);
  const std::vector<DevPrimitive> tris = flatten_primitives(mesh, spheres);
  const std::vector<DevHit> reference = test::brute_force(mesh, spheres, tris, rays);
  for (const int width : {1, 8, 16}) {
    RayTracer tracer(cl, tris, tree, width);
    const std::vector<DevHit> hits = tracer.closest(rays);
    const std::vector<zk_u32> occluded = tracer.occluded(rays);
    const test::Agreement a = test::compare_hits(tris, rays, reference, hits, 1e-5);
    size_t any_mismatch = 0;
    for (size_t i = 0; i < rays.size(); ++i) any_mismatch += occluded[i] != (hits[i].id != ZK_MISS ? 1u : 0u);
    CAPTURE(name, width, cl.device().name, a.rays, a.hits, a.same, a.ties, a.edge_cases, a.wrong, a.max_rel_t,
            any_mismatch);
    CHECK(a.wrong == 0);
    // The device may round differently from the host (a GPU's division): then a ray grazing
    // an edge may go either way, but only such rays, and only rarely.
    CHECK(a.edge_cases <= a.rays / 10000);
    CHECK(a.hits > a.rays / 5);
    // intersect_any is true exactly when the closest hit lies in [tmin, tmax].
    CHECK(any_mismatch == 0);
  }
}

}  // namespace

TEST_CASE("device traversal vs brute force: the Stanford bunny", "[cl]") {
  const Mesh mesh = load_mesh(test::bunny_path());
  check_against_brute_force("bunny", mesh, test::random_rays(mesh, 100003, 1));  // not a multiple of 8 or 16: partial packets too
}

TEST_CASE("device traversal vs brute force: the Utah teapot", "[cl]") {
  const Mesh mesh = load_mesh(test::data_path("teapot/teapot.obj"));
  check_against_brute_force("teapot", mesh, test::random_rays(mesh, 100005, 2));
}

TEST_CASE("device traversal vs brute force: a random triangle soup", "[cl]") {
  const Mesh mesh = test::random_soup(20000, 3);
  check_against_brute_force("soup", mesh, test::random_rays(mesh, 100007, 4));
}

TEST_CASE("device traversal vs brute force: axis-aligned planes, rays along the axes in split planes", "[cl]") {
  const Mesh mesh = test::axis_planes();
  std::vector<DevRay> rays = test::axis_rays(60000, 5);
  const std::vector<DevRay> more = test::random_rays(mesh, 40001, 6);
  rays.insert(rays.end(), more.begin(), more.end());
  check_against_brute_force("axis planes", mesh, rays);
}

TEST_CASE("device traversal vs brute force: triangles and spheres together", "[cl]") {
  const Mesh soup = test::random_soup(5000, 8);
  const std::vector<Sphere3> spheres = test::random_spheres(2000, 9);
  check_against_brute_force("triangles and spheres", soup, test::random_rays(soup, spheres, 100003, 10), spheres);
}

TEST_CASE("device traversal: an empty mesh is missed by every ray", "[cl]") {
  ClContext& cl = test_cl_context();
  Mesh empty;
  const KdTree tree = build_kdtree(empty);
  RayTracer tracer(cl, empty, tree);
  const std::vector<DevRay> rays = test::axis_rays(1000, 7);
  for (const DevHit& h : tracer.closest(rays)) CHECK(h.id == ZK_MISS);
  for (zk_u32 o : tracer.occluded(rays)) CHECK(o == 0u);
}

TEST_CASE("device traversal: packets hand their last lanes on to one-ray walks, and every hit stays the same bit for bit",
          "[cl]") {
  // The bench's ray kinds on the bunny: the incoherent and shadow rays part within a packet,
  // so its sparse nodes are walked lane by lane (kdtree_traverse_packet.cl,
  // ZK_PACKET_ALONE_LANES). Hits must equal the one-ray traversal's exactly: t, id, u, v.
  ClContext& cl = test_cl_context();
  const Mesh mesh = load_mesh(test::bunny_path());
  const KdTree tree = build_kdtree(mesh);
  const std::vector<DevPrimitive> tris = flatten_primitives(mesh);
  RayTracer one(cl, tris, tree, 1), packets(cl, tris, tree, 16);
  const std::vector<DevRay> primary = primary_rays(frame_bounds(mesh.bounds(), 256, 256));
  const std::vector<DevHit> primary_hits = one.closest(primary);
  const std::vector<DevRay> incoherent = incoherent_rays(mesh, primary, primary_hits);
  const std::vector<DevRay> shadow = shadow_rays(mesh, primary, primary_hits, bench_light_position(mesh.bounds()));
  REQUIRE(incoherent.size() > 10000);

  packets.set_lane_stats(true);
  const std::vector<DevHit> a = one.closest(incoherent), b = packets.closest(incoherent);
  const RayTracer::LaneStats lanes = packets.lane_stats();
  CAPTURE(lanes.packets, lanes.visits, lanes.lanes, lanes.alone);
  CHECK(lanes.packets == (incoherent.size() + 15) / 16);
  CHECK(lanes.alone > incoherent.size() / 4);  // the hand-over happens, and often
  CHECK(lanes.occupancy(16) < 0.9);
  size_t differ = 0, hits = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    hits += a[i].id != ZK_MISS;
    differ += a[i].t != b[i].t || a[i].id != b[i].id || a[i].u != b[i].u || a[i].v != b[i].v;
  }
  CHECK(hits > a.size() / 20);  // most leave the bunny; those that do not are the hard ones
  CHECK(differ == 0);

  const std::vector<zk_u32> sa = one.occluded(shadow), sb = packets.occluded(shadow);
  size_t shadow_differ = 0, occluded = 0;
  for (size_t i = 0; i < sa.size(); ++i) shadow_differ += sa[i] != sb[i], occluded += sa[i];
  CHECK(occluded > 0);
  CHECK(occluded < sa.size());
  CHECK(shadow_differ == 0);
}

TEST_CASE("device traversal: rays sorted on the device first give every hit as traced in the given order", "[cl]") {
  // The bench's incoherent and shadow rays on the bunny, shuffled (no coherence left to
  // lose), traced as given and sorted (stages/reorder_rays.cl), at one ray and at 16 per
  // work item: the same t, id, u, v for every ray, and the same occlusion.
  ClContext& cl = test_cl_context();
  const Mesh mesh = load_mesh(test::bunny_path());
  const KdTree tree = build_kdtree(mesh);
  const std::vector<DevPrimitive> tris = flatten_primitives(mesh);
  RayTracer reference(cl, tris, tree, 1);
  const std::vector<DevRay> primary = primary_rays(frame_bounds(mesh.bounds(), 200, 200));
  const std::vector<DevHit> primary_hits = reference.closest(primary);
  std::vector<DevRay> incoherent = incoherent_rays(mesh, primary, primary_hits);
  std::vector<DevRay> shadow = shadow_rays(mesh, primary, primary_hits, bench_light_position(mesh.bounds()));
  incoherent.resize(incoherent.size() - 7);  // not a whole number of sort blocks or packets
  std::mt19937 random(7);
  std::shuffle(incoherent.begin(), incoherent.end(), random);
  std::shuffle(shadow.begin(), shadow.end(), random);
  const std::vector<DevHit> given = reference.closest(incoherent);
  const std::vector<zk_u32> given_occluded = reference.occluded(shadow);
  for (const int width : {1, 16}) {
    RayTracer tracer(cl, tris, tree, width);
    const std::vector<DevHit> unsorted = tracer.closest(incoherent);
    const std::vector<DevHit> sorted = tracer.closest(incoherent, RayTracer::Order::kSorted);
    const std::vector<zk_u32> occluded = tracer.occluded(shadow, RayTracer::Order::kSorted);
    size_t differ = 0, hits = 0, occluded_differ = 0, blocked = 0;
    for (size_t i = 0; i < given.size(); ++i) {
      hits += sorted[i].id != ZK_MISS;
      differ += sorted[i].t != given[i].t || sorted[i].id != given[i].id || sorted[i].u != given[i].u ||
                sorted[i].v != given[i].v || unsorted[i].id != given[i].id || unsorted[i].t != given[i].t;
    }
    for (size_t i = 0; i < shadow.size(); ++i) occluded_differ += occluded[i] != given_occluded[i], blocked += occluded[i];
    CAPTURE(width, incoherent.size(), hits, shadow.size(), blocked);
    CHECK(hits > 0);
    CHECK(blocked > 0);
    CHECK(blocked < shadow.size());
    CHECK(differ == 0);
    CHECK(occluded_differ == 0);
  }
  // The order itself: a permutation, by octant and then the origin's Morton cell on a 2³ grid
  // over the scene's bounds (computed here from the rays), stable inside a key.
  RayTracer tracer(cl, tris, tree, 16);
  tracer.closest(incoherent, RayTracer::Order::kSorted);
  const std::vector<zk_u32> order = tracer.sorted_order(static_cast<zk_u32>(incoherent.size()));
  const Bounds3 b = tracer.tlas().bounds;
  const Vec3 e = b.extent();
  auto key = [&](const DevRay& r) {
    const Vec3 o = ray_org(r), d = ray_dir(r);
    const uint32_t k = (d.x < 0 ? 4u : 0u) | (d.y < 0 ? 2u : 0u) | (d.z < 0 ? 1u : 0u);
    auto cell = [](float x, float lo, float extent) { return (x - lo) * (1.0f / extent) * 2.0f >= 1.0f ? 1u : 0u; };
    return (k << 3) | (cell(o.x, b.min.x, e.x) << 2) | (cell(o.y, b.min.y, e.y) << 1) | cell(o.z, b.min.z, e.z);
  };
  std::vector<bool> seen(order.size(), false);
  size_t repeated = 0, out_of_order = 0, unstable = 0;
  for (size_t i = 0; i < order.size(); ++i) {
    REQUIRE(order[i] < order.size());
    repeated += seen[order[i]];
    seen[order[i]] = true;
    if (i == 0) continue;
    const uint32_t a = key(incoherent[order[i - 1]]), c = key(incoherent[order[i]]);
    out_of_order += a > c;
    unstable += a == c && order[i - 1] > order[i];
  }
  CHECK(repeated == 0);
  CHECK(out_of_order == 0);
  CHECK(unstable == 0);
}
