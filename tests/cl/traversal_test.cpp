// Device traversal (intersect_closest, intersect_any) against brute force on the host.
#include <catch2/catch.hpp>

#include "host/accel/kdtree.h"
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
