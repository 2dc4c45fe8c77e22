// kd-tree quality against an independent reference: a builder written the slow, obvious
// way in this file. Every candidate plane is evaluated by counting the references on each
// side one by one (O(N) per plane, O(N²) per node over the exact candidates), in double,
// with the SAH as kdtree.h states it — none of the builder's sweeps, bins, prefix sums or
// vector lanes. The builder's choices must cost what the reference's best choices cost: at
// the root exactly, over whole trees within a few percent (its binned nodes, the clipping
// margin and float rounding make small differences; a wrong count or a swapped term makes
// large ones).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "host/accel/kdtree.h"
#include "tests/support/test_meshes.h"

using namespace zrak;

namespace {

struct Reference {
  Bounds3 box;  // the triangle clipped to the node
  uint32_t tri;
};

struct Choice {
  int axis = -1;
  float pos = 0.0f;
  double cost = INFINITY;
  bool planar_below = true;
};

double area_of(const Bounds3& b) {
  const double x = double(b.max.x) - b.min.x, y = double(b.max.y) - b.min.y, z = double(b.max.z) - b.min.z;
  return 2.0 * (x * y + y * z + z * x);
}

class SlowBuilder {
 public:
  // `bounds`: the root's. Straddling triangles are clipped to each child grown by a margin
  // of 4e-7 of the scene's largest coordinate, as kdtree.h promises (slivers within
  // rounding of a face are kept, so that no ray can miss them), then cut to the child.
  SlowBuilder(const Mesh& mesh, const KdBuildOptions& opt, int max_depth, const Bounds3& bounds)
      : mesh_(mesh), opt_(opt), max_depth_(max_depth) {
    const Vec3 m = glm::max(glm::abs(bounds.min), glm::abs(bounds.max));
    margin_ = 4e-7f * std::max({m.x, m.y, m.z});
  }

  // The SAH of cutting `box` at `pos` on `axis` with nb references below and na above:
  // traversal + intersection × (1 − bonus when a side is empty) × Σ P(side) × count(side).
  double sah(const Bounds3& box, int axis, float pos, size_t nb, size_t na) const {
    Bounds3 below = box, above = box;
    below.max[axis] = pos;
    above.min[axis] = pos;
    const double bonus = nb == 0 || na == 0 ? opt_.empty_bonus : 0.0;
    const double area = area_of(box);
    return opt_.traversal_cost +
           opt_.intersect_cost * (1.0 - bonus) * (area_of(below) / area * nb + area_of(above) / area * na);
  }

  // The cost of a given plane, references counted one by one: those reaching below it,
  // those reaching above it, those lying in it (on exact candidates they may go to either
  // side, the cheaper; a bin plane sends them below).
  Choice evaluate(const Bounds3& box, const std::vector<Reference>& refs, int axis, float pos, bool planar_free) const {
    size_t nb = 0, na = 0, planar = 0;
    for (const Reference& r : refs) {
      const float lo = r.box.min[axis], hi = r.box.max[axis];
      if (lo == pos && hi == pos) {
        ++planar;
        continue;
      }
      nb += lo < pos;
      na += hi > pos;
    }
    Choice c{axis, pos, sah(box, axis, pos, nb + planar, na), true};
    if (planar_free) {
      const double above = sah(box, axis, pos, nb, na + planar);
      if (above < c.cost) c = {axis, pos, above, false};
    }
    return c;
  }

  // Every exact candidate (each reference's faces inside the node) or every bin plane.
  Choice best(const Bounds3& box, const std::vector<Reference>& refs, bool binned) const {
    Choice best;
    for (int axis = 0; axis < 3; ++axis) {
      const float lo = box.min[axis], hi = box.max[axis];
      if (!(hi > lo)) continue;
      std::vector<float> planes;
      if (binned) {
        const int bins = std::clamp(opt_.bins, 4, 64);
        for (int i = 1; i < bins; ++i) planes.push_back(lo + (hi - lo) * static_cast<float>(i) / static_cast<float>(bins));
      } else {
        for (const Reference& r : refs)
          for (const float p : {r.box.min[axis], r.box.max[axis]})
            if (p > lo && p < hi) planes.push_back(p);
      }
      for (const float p : planes) {
        const Choice c = evaluate(box, refs, axis, p, !binned);
        if (c.cost < best.cost) best = c;
      }
    }
    return best;
  }

  // The same termination as the builder (kdtree.h): a split unless there is none, it costs
  // four leaves' worth on a small node, or three splits in a row did not pay.
  double build(const Bounds3& box, const std::vector<Reference>& refs, int depth, int bad_refines) {
    const size_t n = refs.size();
    const double area = area_of(box);
    const double leaf_cost = opt_.intersect_cost * static_cast<double>(n);
    Choice split;
    if (n > 1 && depth < max_depth_ && area > 0.0) split = best(box, refs, n > static_cast<size_t>(opt_.exact_below));
    if (split.axis >= 0 && split.cost > leaf_cost) ++bad_refines;
    if (split.axis < 0 || (split.cost > 4.0 * leaf_cost && n < 16) || bad_refines >= 3) {
      references += n;
      return opt_.intersect_cost * static_cast<double>(n) * area;
    }
    const int axis = split.axis;
    Bounds3 below_box = box, above_box = box;
    below_box.max[axis] = split.pos;
    above_box.min[axis] = split.pos;
    std::vector<Reference> below, above;
    for (const Reference& r : refs) {
      const float lo = r.box.min[axis], hi = r.box.max[axis];
      if (hi <= split.pos && !(lo == split.pos && !split.planar_below)) {
        below.push_back(r);
      } else if (lo >= split.pos) {
        above.push_back(r);
      } else {
        const Vec3 a = mesh_.vertex(r.tri, 0), b = mesh_.vertex(r.tri, 1), c = mesh_.vertex(r.tri, 2);
        const Bounds3 bb = intersect(clip_triangle_bounds(a, b, c, grown(below_box)), intersect(below_box, r.box));
        const Bounds3 ab = intersect(clip_triangle_bounds(a, b, c, grown(above_box)), intersect(above_box, r.box));
        if (!bb.empty()) below.push_back({bb, r.tri});
        if (!ab.empty()) above.push_back({ab, r.tri});
      }
    }
    return opt_.traversal_cost * area + build(below_box, below, depth + 1, bad_refines) +
           build(above_box, above, depth + 1, bad_refines);
  }

  size_t references = 0;

 private:
  Bounds3 grown(Bounds3 b) const {
    b.min -= Vec3(margin_);
    b.max += Vec3(margin_);
    return b;
  }

  const Mesh& mesh_;
  const KdBuildOptions& opt_;
  const int max_depth_;
  float margin_ = 0.0f;
};

std::vector<Reference> root_references(const Mesh& mesh, Bounds3* bounds) {
  std::vector<Reference> refs;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Vec3 a = mesh.vertex(t, 0), b = mesh.vertex(t, 1), c = mesh.vertex(t, 2);
    if (is_degenerate(a, b, c)) continue;
    Bounds3 box;
    box.extend(a), box.extend(b), box.extend(c);
    refs.push_back({box, static_cast<uint32_t>(t)});
    bounds->extend(box);
  }
  return refs;
}

// The builder's root split, priced by the reference, against the reference's best.
void check_root(const Mesh& mesh, const KdBuildOptions& opt, bool binned) {
  const KdTree tree = build_kdtree(mesh, opt);
  Bounds3 box;
  const std::vector<Reference> refs = root_references(mesh, &box);
  SlowBuilder slow(mesh, opt, tree.stats.max_depth, box);
  const Choice best = slow.best(box, refs, binned);
  REQUIRE(best.axis >= 0);
  REQUIRE(!zk_node_is_leaf(tree.nodes[0]));
  const int axis = static_cast<int>(zk_node_axis(tree.nodes[0]));
  const float pos = zk_node_split(tree.nodes[0]);
  const Choice chosen = slow.evaluate(box, refs, axis, pos, !binned);
  CAPTURE(mesh.triangle_count(), binned, best.axis, best.pos, best.cost, axis, pos, chosen.cost);
  CHECK(chosen.cost <= best.cost * (1.0 + 1e-5));
}

struct TreeCosts {
  double builder = 0.0, reference = 0.0;
  size_t builder_refs = 0, reference_refs = 0;
};

TreeCosts tree_costs(const Mesh& mesh, const KdBuildOptions& opt) {
  const KdTree tree = build_kdtree(mesh, opt);
  Bounds3 box;
  const std::vector<Reference> refs = root_references(mesh, &box);
  SlowBuilder slow(mesh, opt, tree.stats.max_depth, box);
  const double reference = slow.build(box, refs, 0, 0) / area_of(box);
  return {tree.stats.sah_cost, reference, tree.stats.references, slow.references};
}

KdBuildOptions exact_everywhere() {
  KdBuildOptions o;
  o.exact_below = 1 << 30;
  return o;
}

KdBuildOptions binned_everywhere() {
  KdBuildOptions o;
  o.exact_below = 1;
  return o;
}

}  // namespace

TEST_CASE("kd-tree SAH: the root split is the best an exhaustive search finds, exact and binned", "[accel]") {
  const Mesh meshes[] = {test::random_soup(300, 21), test::random_soup(1000, 22), test::axis_planes(),
                         load_mesh(test::data_path("teapot/teapot.obj"))};
  for (const Mesh& mesh : meshes) {
    check_root(mesh, exact_everywhere(), false);
    check_root(mesh, binned_everywhere(), true);
  }
}

TEST_CASE("kd-tree SAH: whole trees cost what trees built the slow way cost", "[accel]") {
  struct Case {
    const char* name;
    Mesh mesh;
    KdBuildOptions opt;
  };
  const Case cases[] = {
      {"soup 1000, exact everywhere", test::random_soup(1000, 23), exact_everywhere()},
      {"axis planes, exact everywhere", test::axis_planes(), exact_everywhere()},
      {"soup 3000, default", test::random_soup(3000, 24), KdBuildOptions{}},
      {"teapot, default", load_mesh(test::data_path("teapot/teapot.obj")), KdBuildOptions{}},
      {"teapot, exact", load_mesh(test::data_path("teapot/teapot.obj")), exact_everywhere()},
      {"teapot, binned", load_mesh(test::data_path("teapot/teapot.obj")), binned_everywhere()},
      {"bunny, default", load_mesh(test::bunny_path()), KdBuildOptions{}},
      {"bunny, binned everywhere", load_mesh(test::bunny_path()), binned_everywhere()},
  };
  for (const Case& c : cases) {
    const TreeCosts t = tree_costs(c.mesh, c.opt);
    CAPTURE(c.name, t.builder, t.reference, t.builder_refs, t.reference_refs);
    // The margin the builder clips with keeps slivers the exact clipping drops: a few more
    // references, never fewer; the cost is the reference's within 1 %.
    CHECK(t.builder <= t.reference * 1.01);
    CHECK(t.builder >= t.reference * 0.99);
    CHECK(t.builder_refs <= t.reference_refs * 1.01 + 16);
  }
}
