// SAH kd-tree construction (see kdtree.h for the tunables).
//
// Each node holds references: a triangle and its bounds clipped to the node ("perfect
// splits", Havran 2000 / Wald & Havran 2006). Big nodes choose their split by binned SAH
// (O(N) per node); nodes under `exact_below` references sweep every exact candidate
// (event sweep with planar events, O(n log n) for small n). With O(N) work per level and
// O(log N) levels, the build is O(N log N). Subtrees near the root are built on their own
// threads and spliced into the depth-first node array.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <future>
#include <sstream>
#include <thread>

#include "host/accel/kdtree.h"
#include "host/core/check.h"

namespace zrak {
namespace {

struct Ref {
  uint32_t tri;
  Bounds3 box;  // the triangle's bounds clipped to the current node
};

enum class Side { kBelow, kAbove };

struct Split {
  int axis = -1;
  float pos = 0.0f;
  float cost = kInfinity;
  Side planar_side = Side::kBelow;  // where triangles lying in the split plane go
};

// What one build task produces: a depth-first node array and its leaf lists, plus the
// numbers the statistics are summed from.
struct Output {
  std::vector<DevKdNode> nodes;
  std::vector<zk_u32> leaf_primitives;
  size_t leaves = 0, empty_leaves = 0;
  int depth = 0;
  double sah_area_cost = 0.0;  // Σ cost × surface area, divided by the root's area at the end

  // Appends `o`, whose node indices and leaf offsets start at zero, after our own.
  void append(const Output& o) {
    const zk_u32 node_base = static_cast<zk_u32>(nodes.size());
    const zk_u32 prim_base = static_cast<zk_u32>(leaf_primitives.size());
    for (DevKdNode n : o.nodes) {
      if (zk_node_is_leaf(n))
        n = zk_make_leaf(zk_node_prim_offset(n) + prim_base, zk_node_prim_count(n));
      else
        n = zk_make_interior(zk_node_axis(n), zk_node_split(n), zk_node_above_child(n) + node_base);
      nodes.push_back(n);
    }
    leaf_primitives.insert(leaf_primitives.end(), o.leaf_primitives.begin(), o.leaf_primitives.end());
    leaves += o.leaves;
    empty_leaves += o.empty_leaves;
    depth = std::max(depth, o.depth);
    sah_area_cost += o.sah_area_cost;
  }
};

class Builder {
 public:
  Builder(const Mesh& mesh, const std::vector<Sphere3>& spheres, const KdBuildOptions& options, int max_depth,
          int parallel_depth, float clip_margin)
      : mesh_(mesh),
        spheres_(spheres),
        opt_(options),
        max_depth_(max_depth),
        parallel_depth_(parallel_depth),
        clip_margin_(clip_margin) {}

  void build(Output& out, const Bounds3& box, std::vector<Ref> refs, int depth, int bad_refines) const {
    const size_t n = refs.size();
    const float area = box.surface_area();
    const float leaf_cost = opt_.intersect_cost * static_cast<float>(n);

    // Choose the split, or decide this node is a leaf.
    Split split;
    if (n > 1 && depth < max_depth_ && area > 0.0f)
      split = n > static_cast<size_t>(opt_.exact_below) ? find_binned(box, refs) : find_exact(box, refs);
    if (split.axis >= 0 && split.cost > leaf_cost) ++bad_refines;
    if (split.axis < 0 || (split.cost > 4.0f * leaf_cost && n < 16) || bad_refines >= 3) {
      make_leaf(out, box, refs, depth);
      return;
    }

    // Partition the references, clipping those that straddle the plane to each child.
    Bounds3 below_box = box, above_box = box;
    below_box.max[split.axis] = split.pos;
    above_box.min[split.axis] = split.pos;
    std::vector<Ref> below, above;
    below.reserve(n);
    above.reserve(n);
    for (const Ref& r : refs) {
      const float lo = r.box.min[split.axis], hi = r.box.max[split.axis];
      if (lo == split.pos && hi == split.pos) {
        (split.planar_side == Side::kBelow ? below : above).push_back(r);
      } else if (hi <= split.pos) {
        below.push_back(r);
      } else if (lo >= split.pos) {
        above.push_back(r);
      } else {
        const Bounds3 bb = clip_reference(r, below_box), ab = clip_reference(r, above_box);
        if (!bb.empty()) below.push_back({r.tri, bb});
        if (!ab.empty()) above.push_back({r.tri, ab});
      }
    }
    refs.clear();
    refs.shrink_to_fit();

    // Emit this node, then the subtree below (next in the array), then the one above.
    const size_t self = out.nodes.size();
    out.nodes.push_back({});
    out.sah_area_cost += opt_.traversal_cost * area;
    if (depth < parallel_depth_ && below.size() + above.size() > 4096) {
      Output below_out, above_out;
      auto task = std::async(std::launch::async, [&] {
        build(below_out, below_box, std::move(below), depth + 1, bad_refines);
      });
      build(above_out, above_box, std::move(above), depth + 1, bad_refines);
      task.get();
      out.append(below_out);
      out.nodes[self] = zk_make_interior(split.axis, split.pos, static_cast<zk_u32>(out.nodes.size()));
      out.append(above_out);
    } else {
      build(out, below_box, std::move(below), depth + 1, bad_refines);
      out.nodes[self] = zk_make_interior(split.axis, split.pos, static_cast<zk_u32>(out.nodes.size()));
      build(out, above_box, std::move(above), depth + 1, bad_refines);
    }
  }

 private:
  // SAH cost of a split with nb references below and na above.
  float sah(const Bounds3& box, int axis, float pos, size_t nb, size_t na, float inv_area) const {
    Bounds3 b = box, a = box;
    b.max[axis] = pos;
    a.min[axis] = pos;
    const float pb = b.surface_area() * inv_area, pa = a.surface_area() * inv_area;
    const float bonus = (nb == 0 || na == 0) ? opt_.empty_bonus : 0.0f;
    return opt_.traversal_cost +
           opt_.intersect_cost * (1.0f - bonus) * (pb * static_cast<float>(nb) + pa * static_cast<float>(na));
  }

  Split find_binned(const Bounds3& box, const std::vector<Ref>& refs) const {
    constexpr int kMaxBins = 64;
    const int nbins = std::clamp(opt_.bins, 4, kMaxBins);
    const float inv_area = 1.0f / box.surface_area();
    // One pass over the references fills the bins of all three axes.
    uint32_t starts[3][kMaxBins] = {}, ends[3][kMaxBins] = {};
    Vec3 scale;
    for (int a = 0; a < 3; ++a) {
      const float extent = box.max[a] - box.min[a];
      scale[a] = extent > 0.0f ? static_cast<float>(nbins) / extent : 0.0f;
    }
    const float top = static_cast<float>(nbins - 1);
    for (const Ref& r : refs)
      for (int a = 0; a < 3; ++a) {
        // Clamped in float, so that rounding at the node's faces stays in range.
        ++starts[a][static_cast<int>(std::clamp((r.box.min[a] - box.min[a]) * scale[a], 0.0f, top))];
        ++ends[a][static_cast<int>(std::clamp((r.box.max[a] - box.min[a]) * scale[a], 0.0f, top))];
      }
    Split best;
    for (int axis = 0; axis < 3; ++axis) {
      const float lo = box.min[axis], extent = box.max[axis] - lo;
      if (!(extent > 0.0f)) continue;
      // Plane i lies between bins i-1 and i: a reference whose start bin is below i has
      // a part below the plane; one whose end bin is at or above i, a part above.
      size_t nb = 0, na = refs.size();
      for (int i = 1; i < nbins; ++i) {
        nb += starts[axis][i - 1];
        na -= ends[axis][i - 1];
        const float pos = lo + extent * static_cast<float>(i) / static_cast<float>(nbins);
        const float cost = sah(box, axis, pos, nb, na, inv_area);
        if (cost < best.cost) best = {axis, pos, cost, Side::kBelow};
      }
    }
    return best;
  }

  // Wald & Havran's sweep over sorted events: at equal positions, ends come before planar
  // events before starts, so the counts at each candidate are exact.
  Split find_exact(const Bounds3& box, const std::vector<Ref>& refs) const {
    enum : uint8_t { kEnd = 0, kPlanar = 1, kStart = 2 };
    struct Event {
      float pos;
      uint8_t type;
      bool operator<(const Event& o) const { return pos < o.pos || (pos == o.pos && type < o.type); }
    };
    const float inv_area = 1.0f / box.surface_area();
    Split best;
    thread_local std::vector<Event> events;  // reused: small nodes are many
    for (int axis = 0; axis < 3; ++axis) {
      if (!(box.max[axis] > box.min[axis])) continue;
      events.clear();
      for (const Ref& r : refs) {
        const float lo = r.box.min[axis], hi = r.box.max[axis];
        if (lo == hi) {
          events.push_back({lo, kPlanar});
        } else {
          events.push_back({lo, kStart});
          events.push_back({hi, kEnd});
        }
      }
      std::sort(events.begin(), events.end());
      size_t nb = 0, na = refs.size();
      for (size_t i = 0; i < events.size();) {
        const float pos = events[i].pos;
        size_t ends = 0, planar = 0, starts = 0;
        for (; i < events.size() && events[i].pos == pos && events[i].type == kEnd; ++i) ++ends;
        for (; i < events.size() && events[i].pos == pos && events[i].type == kPlanar; ++i) ++planar;
        for (; i < events.size() && events[i].pos == pos && events[i].type == kStart; ++i) ++starts;
        na -= planar + ends;
        if (pos > box.min[axis] && pos < box.max[axis]) {
          const float cost_below = sah(box, axis, pos, nb + planar, na, inv_area);
          const float cost_above = sah(box, axis, pos, nb, na + planar, inv_area);
          const float cost = std::min(cost_below, cost_above);
          if (cost < best.cost)
            best = {axis, pos, cost, cost_below <= cost_above ? Side::kBelow : Side::kAbove};
        }
        nb += starts + planar;
      }
    }
    return best;
  }

  void make_leaf(Output& out, const Bounds3& box, const std::vector<Ref>& refs, int depth) const {
    if (refs.size() >= (size_t(1) << 30))
      throw Error("a kd-tree leaf of " + std::to_string(refs.size()) + " triangles: more than a node can count (2^30)");
    out.nodes.push_back(zk_make_leaf(static_cast<zk_u32>(out.leaf_primitives.size()), static_cast<zk_u32>(refs.size())));
    for (const Ref& r : refs) out.leaf_primitives.push_back(r.tri);
    ++out.leaves;
    if (refs.empty()) ++out.empty_leaves;
    out.depth = std::max(out.depth, depth);
    out.sah_area_cost += opt_.intersect_cost * static_cast<double>(refs.size()) * box.surface_area();
  }

  // Clipping rounds: a triangle that touches a child within rounding error of its faces
  // might be clipped away although a ray could still meet it there. Clipping to the box
  // grown by a few ulps of the scene keeps such slivers (a few more references, no misses).
  Bounds3 clip_conservative(const Vec3& a, const Vec3& b, const Vec3& c, const Bounds3& box) const {
    Bounds3 grown = box;
    grown.min -= Vec3(clip_margin_);
    grown.max += Vec3(clip_margin_);
    const Bounds3 clipped = clip_triangle_bounds(a, b, c, grown);
    return clipped.empty() ? clipped : intersect(clipped, box);
  }

  // The reference's bounds in a child: a triangle clipped exactly (perfect splits); a sphere's
  // box cut to the child, or nothing when the sphere does not reach into it.
  Bounds3 clip_reference(const Ref& r, const Bounds3& child) const {
    const Bounds3 box = intersect(r.box, child);
    if (r.tri < mesh_.triangle_count())
      return clip_conservative(mesh_.vertex(r.tri, 0), mesh_.vertex(r.tri, 1), mesh_.vertex(r.tri, 2), box);
    const Sphere3& s = spheres_[r.tri - mesh_.triangle_count()];
    const Vec3 nearest = glm::clamp(s.center, child.min, child.max);
    const float reach = s.radius + clip_margin_;
    return glm::dot(nearest - s.center, nearest - s.center) <= reach * reach ? box : Bounds3{};
  }

  const Mesh& mesh_;
  const std::vector<Sphere3>& spheres_;
  const KdBuildOptions& opt_;
  const int max_depth_;
  const int parallel_depth_;
  const float clip_margin_;
};

// Clips the polygon `in` to the half-space (keep_below ? x[axis] <= pos : x[axis] >= pos).
int clip_polygon(const Vec3* in, int n, Vec3* out, int axis, float pos, bool keep_below) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3& p = in[i];
    const Vec3& q = in[(i + 1) % n];
    const float dp = keep_below ? pos - p[axis] : p[axis] - pos;
    const float dq = keep_below ? pos - q[axis] : q[axis] - pos;
    if (dp >= 0.0f) out[m++] = p;
    if ((dp > 0.0f && dq < 0.0f) || (dp < 0.0f && dq > 0.0f)) {
      Vec3 x = p + (q - p) * (dp / (dp - dq));
      x[axis] = pos;  // exactly on the plane, whatever the rounding
      out[m++] = x;
    }
  }
  return m;
}

}  // namespace

Bounds3 clip_triangle_bounds(const Vec3& a, const Vec3& b, const Vec3& c, const Bounds3& box) {
  Bounds3 whole;
  whole.extend(a);
  whole.extend(b);
  whole.extend(c);
  // A triangle clipped by 6 planes has at most 9 vertices. Planes the whole triangle lies
  // inside of cut nothing (nor from any part of it): skip them.
  std::array<Vec3, 16> buf0{a, b, c}, buf1{};
  Vec3* cur = buf0.data();
  Vec3* next = buf1.data();
  int n = 3;
  for (int axis = 0; axis < 3 && n > 0; ++axis) {
    if (whole.min[axis] < box.min[axis]) {
      n = clip_polygon(cur, n, next, axis, box.min[axis], false);
      std::swap(cur, next);
    }
    if (n > 0 && whole.max[axis] > box.max[axis]) {
      n = clip_polygon(cur, n, next, axis, box.max[axis], true);
      std::swap(cur, next);
    }
  }
  Bounds3 r;
  for (int i = 0; i < n; ++i) r.extend(cur[i]);
  return n > 0 ? intersect(r, box) : Bounds3{};
}

KdTree build_kdtree(const Mesh& mesh, const KdBuildOptions& options) {
  static const std::vector<Sphere3> kNoSpheres;
  return build_kdtree(mesh, kNoSpheres, options);
}

KdTree build_kdtree(const Mesh& mesh, const std::vector<Sphere3>& spheres, const KdBuildOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  KdTree tree;
  if (mesh.triangle_count() + spheres.size() >= size_t(ZK_MISS))
    throw Error("too many primitives for 32-bit ids: " + std::to_string(mesh.triangle_count() + spheres.size()));

  // References for every primitive that can be hit: triangles (ids 0 … T-1), spheres (T …).
  std::vector<Ref> refs;
  refs.reserve(mesh.triangle_count() + spheres.size());
  for (size_t i = 0; i < mesh.triangle_count(); ++i) {
    const Vec3 a = mesh.vertex(i, 0), b = mesh.vertex(i, 1), c = mesh.vertex(i, 2);
    if (is_degenerate(a, b, c)) continue;
    Bounds3 box;
    box.extend(a);
    box.extend(b);
    box.extend(c);
    refs.push_back({static_cast<uint32_t>(i), box});
    tree.bounds.extend(box);
  }
  for (size_t i = 0; i < spheres.size(); ++i) {
    const Sphere3& s = spheres[i];
    if (!(s.radius > 0.0f) || !is_finite(s.center) || !std::isfinite(s.radius)) continue;  // nothing to hit
    Bounds3 box;
    box.min = s.center - Vec3(s.radius);
    box.max = s.center + Vec3(s.radius);
    refs.push_back({static_cast<uint32_t>(mesh.triangle_count() + i), box});
    tree.bounds.extend(box);
  }

  const size_t n = refs.size();
  int max_depth = options.max_depth;
  if (max_depth <= 0)
    max_depth = static_cast<int>(std::lround(8.0 + 1.3 * std::log2(static_cast<double>(std::max<size_t>(n, 1)))));
  max_depth = std::min(max_depth, ZK_KD_MAX_DEPTH);

  int parallel_depth = 0;
  if (options.parallel) {
    const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    parallel_depth = static_cast<int>(std::ceil(std::log2(static_cast<double>(threads)))) + 2;
  }

  const Vec3 magnitude = glm::max(glm::abs(tree.bounds.min), glm::abs(tree.bounds.max));
  const float clip_margin = tree.bounds.empty() ? 0.0f : 4e-7f * std::max({magnitude.x, magnitude.y, magnitude.z});

  Output out;
  Builder(mesh, spheres, options, max_depth, parallel_depth, clip_margin).build(out, tree.bounds, std::move(refs), 0, 0);
  ZK_ASSERT(out.depth <= ZK_KD_MAX_DEPTH, "kd-tree deeper than the device traversal stack");
  // The 8-byte node keeps child indices and leaf counts in 30 bits, leaf offsets in 32.
  if (out.nodes.size() >= (size_t(1) << 30) || out.leaf_primitives.size() >= (size_t(1) << 32))
    throw Error("the kd-tree over " + std::to_string(n) + " triangles would have " + std::to_string(out.nodes.size()) +
                " nodes and " + std::to_string(out.leaf_primitives.size()) +
                " leaf entries: more than its 8-byte nodes can index (2^30 nodes, 2^32 entries)");

  tree.nodes = std::move(out.nodes);
  tree.leaf_primitives = std::move(out.leaf_primitives);
  KdBuildStats& s = tree.stats;
  s.primitives = n;
  s.nodes = tree.nodes.size();
  s.leaves = out.leaves;
  s.empty_leaves = out.empty_leaves;
  s.references = tree.leaf_primitives.size();
  s.depth = out.depth;
  s.max_depth = max_depth;
  const size_t full = s.leaves - s.empty_leaves;
  s.mean_leaf_primitives = full > 0 ? static_cast<double>(s.references) / static_cast<double>(full) : 0.0;
  const double root_area = tree.bounds.surface_area();
  s.sah_cost = root_area > 0.0 ? out.sah_area_cost / root_area : 0.0;
  s.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return tree;
}

std::string format_stats(const KdBuildStats& s) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << s.primitives << " primitives, " << s.nodes << " nodes, " << s.leaves << " leaves (" << s.empty_leaves
    << " empty), depth " << s.depth << "/" << s.max_depth << ", " << s.mean_leaf_primitives
    << " primitives per leaf, " << s.references << " references, SAH cost " << s.sah_cost << ", built in "
    << s.build_ms << " ms";
  return o.str();
}

}  // namespace zrak
