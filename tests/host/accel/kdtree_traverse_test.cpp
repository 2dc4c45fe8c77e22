// The CPU reference traversal against brute force (the device is checked the same way in
// tests/cl/traversal_test.cpp).
#include <catch2/catch.hpp>

#include "host/accel/kdtree.h"
#include "host/device/flatten.h"
#include "tests/support/test_meshes.h"

using namespace zrak;

TEST_CASE("CPU kd-tree traversal agrees with brute force", "[accel]") {
  struct Case {
    const char* name;
    Mesh mesh;
    std::vector<DevRay> rays;
    std::vector<Sphere3> spheres = {};
  };
  std::vector<Case> cases;
  {
    Mesh soup = test::random_soup(4000, 21);
    std::vector<DevRay> rays = test::random_rays(soup, 20000, 22);
    cases.push_back({"soup", std::move(soup), std::move(rays)});
  }
  {
    Mesh planes = test::axis_planes();
    std::vector<DevRay> rays = test::axis_rays(20000, 23);
    const std::vector<DevRay> more = test::random_rays(planes, 20000, 24);
    rays.insert(rays.end(), more.begin(), more.end());
    cases.push_back({"axis planes", std::move(planes), std::move(rays)});
  }
  {
    Mesh soup = test::random_soup(1500, 25);
    std::vector<Sphere3> spheres = test::random_spheres(500, 26);
    std::vector<DevRay> rays = test::random_rays(soup, spheres, 20000, 27);
    cases.push_back({"triangles and spheres", std::move(soup), std::move(rays), std::move(spheres)});
  }
  for (const Case& c : cases) {
    const KdTree tree = build_kdtree(c.mesh, c.spheres);
    const std::vector<DevPrimitive> tris = flatten_primitives(c.mesh, c.spheres);
    const std::vector<DevHit> reference = test::brute_force(c.mesh, c.spheres, tris, c.rays);
    std::vector<DevHit> kd(c.rays.size());
    size_t any_mismatch = 0;
    for (size_t i = 0; i < c.rays.size(); ++i) {
      kd[i] = kd_closest(tree, tris.data(), c.rays[i]);
      any_mismatch += kd_any(tree, tris.data(), c.rays[i]) != (kd[i].id != ZK_MISS);
    }
    const test::Agreement a = test::compare_hits(tris, c.rays, reference, kd, 1e-5);
    CAPTURE(c.name, a.rays, a.hits, a.same, a.ties, a.edge_cases, a.wrong, a.max_rel_t);
    // Same arithmetic on the same records: only the visiting order can differ (ties).
    CHECK(a.wrong == 0);
    CHECK(a.edge_cases == 0);
    CHECK(a.hits > a.rays / 5);
    CHECK(any_mismatch == 0);
  }
}

TEST_CASE("the tests' culled brute force gives exactly brute_closest's answers", "[accel]") {
  const Mesh mesh = load_mesh(test::data_path("teapot/teapot.obj"));
  const std::vector<DevPrimitive> tris = flatten_primitives(mesh);
  std::vector<DevRay> rays = test::random_rays(mesh, 8000, 31);
  const std::vector<DevRay> axis = test::axis_rays(2000, 32);
  rays.insert(rays.end(), axis.begin(), axis.end());
  const std::vector<DevHit> culled = test::brute_force(mesh, tris, rays);
  size_t hits = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    const DevHit plain = brute_closest(tris.data(), tris.size(), rays[i]);
    CAPTURE(i);
    REQUIRE(culled[i].id == plain.id);
    REQUIRE(culled[i].t == plain.t);
    hits += plain.id != ZK_MISS;
  }
  CHECK(hits > rays.size() / 5);
}
