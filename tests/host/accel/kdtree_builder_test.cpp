// kd-tree invariants: nesting boxes, bounded depth, and every triangle present in every
// leaf that its clipped part reaches into (so no ray can miss it).
#include <catch2/catch.hpp>

#include <algorithm>
#include <functional>

#include "host/accel/kdtree.h"
#include "host/core/check.h"
#include "tests/support/test_meshes.h"

using namespace zrak;

namespace {

struct Invariants {
  size_t leaves = 0, empty_leaves = 0, references = 0;
  int depth = 0;
  bool boxes_nest = true;
  size_t missing = 0;  // (triangle, leaf) pairs where the triangle enters the leaf but is not listed
};

// Walks the tree with the node boxes, checking each leaf against every triangle.
Invariants check_tree(const Mesh& mesh, const KdTree& tree) {
  Invariants inv;
  const Vec3 magnitude = glm::max(glm::abs(tree.bounds.min), glm::abs(tree.bounds.max));
  const float eps = 1e-5f * std::max({magnitude.x, magnitude.y, magnitude.z});
  std::vector<Bounds3> tri_bounds(mesh.triangle_count());
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) tri_bounds[t].extend(mesh.vertex(t, k));
  std::function<void(zk_u32, const Bounds3&, int)> walk = [&](zk_u32 index, const Bounds3& box, int depth) {
    const DevKdNode n = tree.nodes.at(index);
    inv.depth = std::max(inv.depth, depth);
    if (zk_node_is_leaf(n)) {
      ++inv.leaves;
      const zk_u32 count = zk_node_prim_count(n), offset = zk_node_prim_offset(n);
      inv.empty_leaves += count == 0;
      inv.references += count;
      std::vector<bool> listed(mesh.triangle_count(), false);
      for (zk_u32 i = 0; i < count; ++i) listed.at(tree.leaf_primitives.at(offset + i)) = true;
      for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        const Vec3 a = mesh.vertex(t, 0), b = mesh.vertex(t, 1), c = mesh.vertex(t, 2);
        if (is_degenerate(a, b, c) || intersect(tri_bounds[t], box).empty()) continue;
        // Entering the leaf means reaching more than rounding error (1e-5 of the scene)
        // into it; slivers below that are the traversal tests' business (edge cases).
        // (A leaf thinner than that in some axis has no inside at all.)
        Bounds3 core = box;
        core.min += Vec3(eps);
        core.max -= Vec3(eps);
        const bool inside = !core.empty() && !clip_triangle_bounds(a, b, c, core).empty();
        if (inside && !listed[t]) ++inv.missing;
      }
      return;
    }
    const int axis = static_cast<int>(zk_node_axis(n));
    const float split = zk_node_split(n);
    if (!(split >= box.min[axis] && split <= box.max[axis])) inv.boxes_nest = false;
    Bounds3 below = box, above = box;
    below.max[axis] = split;
    above.min[axis] = split;
    walk(index + 1, below, depth + 1);
    walk(zk_node_above_child(n), above, depth + 1);
  };
  walk(0, tree.bounds, 0);
  return inv;
}

}  // namespace

TEST_CASE("kd-tree invariants on a random soup, the axis planes and the teapot", "[accel]") {
  const Mesh meshes[] = {test::random_soup(3000, 11), test::axis_planes(), load_mesh(test::data_path("teapot/teapot.obj"))};
  for (const Mesh& mesh : meshes) {
    for (const bool parallel : {false, true}) {
      KdBuildOptions opt;
      opt.parallel = parallel;
      const KdTree tree = build_kdtree(mesh, opt);
      const Invariants inv = check_tree(mesh, tree);
      CAPTURE(mesh.triangle_count(), parallel, format_stats(tree.stats));
      CHECK(inv.boxes_nest);
      CHECK(inv.missing == 0);
      CHECK(inv.depth <= tree.stats.max_depth);
      CHECK(tree.stats.max_depth <= ZK_KD_MAX_DEPTH);
      CHECK(inv.leaves == tree.stats.leaves);
      CHECK(inv.empty_leaves == tree.stats.empty_leaves);
      CHECK(inv.references == tree.stats.references);
      CHECK(tree.stats.nodes == 2 * tree.stats.leaves - 1);
      CHECK(tree.stats.sah_cost > 0.0);
      // A real split happened and leaves are small: the SAH is doing its job.
      CHECK(tree.stats.leaves > 1);
      CHECK(tree.stats.mean_leaf_primitives < 16.0);
    }
  }
}

namespace {

void require_same_tree(const KdTree& a, const KdTree& b) {
  REQUIRE(a.nodes.size() == b.nodes.size());
  size_t differ = 0;  // the first node that differs (one check: the trees are big)
  while (differ < a.nodes.size() && a.nodes[differ].word0 == b.nodes[differ].word0 &&
         a.nodes[differ].word1 == b.nodes[differ].word1)
    ++differ;
  CAPTURE(differ);
  REQUIRE(differ == a.nodes.size());
  CHECK(a.leaf_primitives == b.leaf_primitives);
  CHECK(a.stats.leaves == b.stats.leaves);
  CHECK(a.stats.references == b.stats.references);
  CHECK(a.stats.depth == b.stats.depth);
}

}  // namespace

TEST_CASE("kd-tree: the parallel build makes the same tree as the serial one", "[accel]") {
  KdBuildOptions serial;
  serial.parallel = false;
  // 20000 triangles: subtrees as tasks. 40000 (with spheres): the nodes near the root bin
  // and partition in slices on all threads too (from 2^15 references).
  const Mesh small = test::random_soup(20000, 5), big = test::random_soup(40000, 6);
  const std::vector<Sphere3> spheres = test::random_spheres(3000, 7);
  require_same_tree(build_kdtree(small, serial), build_kdtree(small));
  const KdTree a = build_kdtree(big, spheres, serial);
  for (int run = 0; run < 2; ++run) require_same_tree(a, build_kdtree(big, spheres));
}

TEST_CASE("kd-tree: trees built side by side by run_in_parallel are the serial trees", "[accel]") {
  std::vector<Mesh> meshes;
  for (uint32_t i = 0; i < 12; ++i) meshes.push_back(test::random_soup(500 + 4000 * (i % 4), 40 + i));
  KdBuildOptions serial;
  serial.parallel = false;
  std::vector<KdTree> trees(meshes.size());
  run_in_parallel(meshes.size(), [&](size_t i) { trees[i] = build_kdtree(meshes[i]); });
  for (size_t i = 0; i < meshes.size(); ++i) require_same_tree(build_kdtree(meshes[i], serial), trees[i]);

  // A job's exception reaches the caller once every job has finished.
  std::vector<int> done(8, 0);
  CHECK_THROWS_WITH(run_in_parallel(done.size(),
                                    [&](size_t i) {
                                      done[i] = 1;
                                      if (i == 5) throw Error("job 5 failed");
                                    }),
                    "job 5 failed");
  CHECK(std::count(done.begin(), done.end(), 1) == 8);
  run_in_parallel(0, [](size_t) { FAIL("no jobs to run"); });
}

TEST_CASE("kd-tree: depth limit, empty and degenerate input", "[accel]") {
  const Mesh soup = test::random_soup(5000, 3);
  KdBuildOptions opt;
  opt.max_depth = 6;
  const KdTree shallow = build_kdtree(soup, opt);
  CHECK(shallow.stats.depth <= 6);
  CHECK(check_tree(soup, shallow).missing == 0);

  Mesh empty;
  const KdTree none = build_kdtree(empty);
  CHECK(none.nodes.size() == 1);
  CHECK(zk_node_is_leaf(none.nodes[0]));
  CHECK(none.bounds.empty());

  Mesh flat;  // only degenerate triangles: nothing to hit
  flat.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  flat.triangles = {{0, 1, 2}, {0, 0, 1}};
  validate_mesh(flat);
  CHECK(flat.degenerate_count == 2);
  const KdTree t = build_kdtree(flat);
  CHECK(t.stats.primitives == 0);
  CHECK(t.leaf_primitives.empty());
}

TEST_CASE("clip_triangle_bounds is the exact box of the clipped triangle", "[accel]") {
  const Vec3 a(0, 0, 0), b(4, 0, 0), c(0, 4, 0);
  Bounds3 box;
  box.min = {1, 1, -1};
  box.max = {2, 2, 1};
  Bounds3 r = clip_triangle_bounds(a, b, c, box);
  CHECK(r.min == Vec3(1, 1, 0));
  CHECK(r.max == Vec3(2, 2, 0));
  // The box's corner (3, 3) lies beyond the hypotenuse x + y = 4: the clip is a pentagon.
  box.min = {1, 1, -1};
  box.max = {3, 3, 1};
  r = clip_triangle_bounds(a, b, c, box);
  CHECK(r.max.x == Approx(3.0f));
  CHECK(r.max.y == Approx(3.0f));
  // A box the triangle's bounds overlap but the triangle misses.
  box.min = {3, 3, -1};
  box.max = {4, 4, 1};
  CHECK(clip_triangle_bounds(a, b, c, box).empty());
}

// Issue 11's reproducer: finite coordinates of ±2e38 made the binned SAH's extent overflow to
// infinity, its bin scale 0 and inf · 0 a NaN bin index (INT_MIN): a write far outside the
// bin counts, a segfault in Release. zrak accepts |x| <= 1e18 (host/core/math.h), and there
// the build works with the extents at their largest.
TEST_CASE("kd-tree: coordinates at the limit build, beyond it are refused", "[accel]") {
  // A soup big enough for binned nodes (more than exact_below references), stretched to
  // the limit on every axis, with triangles at both ends.
  Mesh wide = test::random_soup(2000, 7);
  const Bounds3 b = wide.bounds();
  for (Vec3& p : wide.positions) p = (p - b.center()) / (0.5f * b.extent()) * kMaxCoordinate;
  for (Vec3& p : wide.positions) p = glm::clamp(p, Vec3(-kMaxCoordinate), Vec3(kMaxCoordinate));
  validate_mesh(wide);
  REQUIRE(wide.degenerate_count < wide.triangle_count());
  const KdTree tree = build_kdtree(wide);
  CHECK(std::isfinite(tree.stats.sah_cost));
  CHECK(tree.bounds.max.x == kMaxCoordinate);
  CHECK(tree.bounds.min.x == -kMaxCoordinate);
  CHECK(tree.stats.nodes > 1);  // binned splits happened, and none wrote out of bounds
  CHECK(check_tree(wide, tree).missing == 0);

  Mesh huge = wide;
  huge.positions[huge.triangles[0][0]] = Vec3(2e38f, -2e38f, 2e38f);
  CHECK_THROWS_WITH(build_kdtree(huge), Catch::Contains("beyond ±1e18") && Catch::Contains("triangle 0"));
  std::vector<Sphere3> spheres = {{Vec3(0.0f), 1.0f}, {Vec3(-2e38f, 0.0f, 0.0f), 1.0f}};
  CHECK_THROWS_WITH(build_kdtree(wide, spheres), Catch::Contains("sphere 1") && Catch::Contains("beyond ±1e18"));
  // A loaded mesh never gets that far: validate_mesh names the vertex.
  CHECK_THROWS_WITH(validate_mesh(huge), Catch::Contains("vertex " + std::to_string(huge.triangles[0][0])) &&
                                             Catch::Contains("beyond ±1e18"));
}
