// SAH kd-tree construction (see kdtree.h for the tunables).
//
// Each node holds references: a primitive (triangle or sphere) and its bounds clipped to the
// node ("perfect splits", Havran 2000 / Wald & Havran 2006; clip_triangle.cpp). Big nodes
// choose their split by binned SAH (O(N) per node); nodes under `exact_below` references
// sweep every exact candidate (event sweep with planar events, O(n log n) for small n). With O(N) work per level and
// O(log N) levels, the build is O(N log N). Subtrees near the root are built on their own
// threads and spliced into the depth-first node array. The SAH is in kdtree_sah.h, the
// statistics' text in kdtree_stats.cpp.
#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <future>
#include <memory>
#include <string>
#include <thread>

#include "host/accel/clip_triangle.h"
#include "host/accel/kd_simd.h"
#include "host/accel/kdtree.h"
#include "host/accel/kdtree_sah.h"
#include "host/core/check.h"

namespace zrak {
namespace {

using kd::BoxV;
using kd::F4;
using kd::I4;
using kd::SahEval;
using kd::splat;
using kd::TriVerts;

// 32 bytes, the box first: the binning loads min.xyz + max.x and min.z + max.xyz as two
// 4-float vectors without reading past the reference.
struct Ref {
  Bounds3 box;    // the primitive's bounds clipped to the current node
  uint32_t prim;  // triangle id (0 … T-1) or T + sphere index
  uint32_t pad;
};

enum class Side { kBelow, kAbove };

struct Split {
  int axis = -1;
  float pos = 0.0f;
  float cost = kInfinity;
  Side planar_side = Side::kBelow;  // where primitives lying in the split plane go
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
    nodes.reserve(nodes.size() + o.nodes.size());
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

// A growable array of references that keeps its memory from node to node (it only grows),
// raw memory that the partition writes whole references into (nothing to construct first).
class RefBuffer {
 public:
  Ref* reserve(size_t n) {
    if (n > capacity_) {
      capacity_ = std::max(n, capacity_ + capacity_ / 2);
      data_.reset(static_cast<Ref*>(::operator new(capacity_ * sizeof(Ref))));
    }
    return data_.get();
  }

 private:
  struct Free {
    void operator()(Ref* p) const { ::operator delete(p); }
  };
  std::unique_ptr<Ref, Free> data_;
  size_t capacity_ = 0;
};

// One build task's memory: the children's references of the node at each depth. A node's
// references live in its parent's level until both its subtrees are built.
struct Scratch {
  RefBuffer below[ZK_KD_MAX_DEPTH + 2], above[ZK_KD_MAX_DEPTH + 2];
};

class Builder {
 public:
  Builder(const Mesh& mesh, const TriVerts* tris, const std::vector<Sphere3>& spheres, const KdBuildOptions& options,
          int max_depth, int parallel_depth, float clip_margin)
      : mesh_(mesh),
        tris_(tris),
        spheres_(spheres),
        opt_(options),
        max_depth_(max_depth),
        parallel_depth_(parallel_depth),
        clip_margin_(clip_margin) {}

  // Builds the subtree over refs[0 … n-1] (which stay untouched) into `out`.
  void build(Output& out, Scratch& scratch, const Bounds3& box, const Ref* refs, size_t n, int depth,
             int bad_refines) const {
    const float area = box.surface_area();
    const float leaf_cost = opt_.intersect_cost * static_cast<float>(n);

    // Choose the split, or decide this node is a leaf.
    Split split;
    if (n > 1 && depth < max_depth_ && area > 0.0f)
      split = n > static_cast<size_t>(opt_.exact_below) ? find_binned(box, refs, n) : find_exact(box, refs, n);
    if (split.axis >= 0 && split.cost > leaf_cost) ++bad_refines;
    if (split.axis < 0 || (split.cost > 4.0f * leaf_cost && n < 16) || bad_refines >= 3) {
      make_leaf(out, box, refs, n, depth);
      return;
    }

    // Partition the references, clipping those that straddle the plane to each child.
    const int axis = split.axis;
    const float pos = split.pos;
    Bounds3 below_box = box, above_box = box;
    below_box.max[axis] = pos;
    above_box.min[axis] = pos;
    Ref* const below = scratch.below[depth].reserve(n);
    Ref* const above = scratch.above[depth].reserve(n);
    size_t nb = 0, na = 0;
    const bool planar_below = split.planar_side == Side::kBelow;
    for (size_t i = 0; i < n; ++i) {
      const Ref& r = refs[i];
      const float* const b = &r.box.min.x;  // min.xyz, max.xyz (a glm index would branch)
      const float lo = b[axis], hi = b[3 + axis];
      if (hi <= pos) {
        if (lo == pos && !planar_below)
          above[na++] = r;  // lying in the plane
        else
          below[nb++] = r;
      } else if (lo >= pos) {
        above[na++] = r;
      } else {
        Bounds3 bb, ab;
        clip_reference(r, below_box, above_box, bb, ab);
        if (!bb.empty()) below[nb++] = {bb, r.prim, 0};
        if (!ab.empty()) above[na++] = {ab, r.prim, 0};
      }
    }

    // Emit this node, then the subtree below (next in the array), then the one above.
    const size_t self = out.nodes.size();
    out.nodes.push_back({});
    out.sah_area_cost += opt_.traversal_cost * area;
    if (depth < parallel_depth_ && nb + na > 4096) {
      // The subtree below goes straight on after this node, on a thread of its own; the
      // one above into an array of its own, appended when both are done.
      Output above_out;
      auto task = std::async(std::launch::async, [&] {
        Scratch own;
        build(out, own, below_box, below, nb, depth + 1, bad_refines);
      });
      // (Should this throw, the future's destructor waits for the task before `out` goes.)
      build(above_out, scratch, above_box, above, na, depth + 1, bad_refines);
      task.get();
      out.nodes[self] = zk_make_interior(axis, pos, static_cast<zk_u32>(out.nodes.size()));
      out.append(above_out);
    } else {
      build(out, scratch, below_box, below, nb, depth + 1, bad_refines);
      out.nodes[self] = zk_make_interior(axis, pos, static_cast<zk_u32>(out.nodes.size()));
      build(out, scratch, above_box, above, na, depth + 1, bad_refines);
    }
  }

 private:
  Split find_binned(const Bounds3& box, const Ref* refs, size_t n) const {
    constexpr int kMaxBins = 64;
    const int nbins = std::clamp(opt_.bins, 4, kMaxBins);
    // One pass over the references fills the bins of all three axes.
    uint32_t starts[3][kMaxBins], ends[3][kMaxBins];
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < nbins; ++i) starts[a][i] = ends[a][i] = 0;
    float scale[3];
    for (int a = 0; a < 3; ++a) {
      const float extent = box.max[a] - box.min[a];
      scale[a] = extent > 0.0f ? static_cast<float>(nbins) / extent : 0.0f;
    }
    // Lanes: start x, y, z, end x from min.xyz + max.x; start z, end x, y, z from min.z +
    // max.xyz. Clamped in float, so that rounding at the node's faces stays in range (the
    // coordinates are finite: clamping by max and min is std::clamp).
    const F4 off0 = {box.min.x, box.min.y, box.min.z, box.min.x};
    const F4 off1 = {box.min.z, box.min.x, box.min.y, box.min.z};
    const F4 sc0 = {scale[0], scale[1], scale[2], scale[0]};
    const F4 sc1 = {scale[2], scale[0], scale[1], scale[2]};
    const F4 zero = splat(0.0f), top = splat(static_cast<float>(nbins - 1));
    // The planes exactly as the cost loop below computes them: plane i (1 … nbins-1) lies
    // between bins i-1 and i. Rounding in the scaled coordinate can put a face that lies on
    // (or within an ulp of) a plane into the bin on the wrong side of it; each bin is then
    // corrected against the planes themselves, so that the counts are exact: a reference
    // counts below plane i when its lower face is below it (or it lies in the plane: the
    // partition sends those below), above when its upper face is above it. A face on a
    // plane is common: the planes of a symmetric model's box halve it where its mirror
    // plane is, and the faces of axis-aligned geometry meet the planes of its bounds.
    float plane_at[3][kMaxBins + 1];
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i <= nbins; ++i)
        plane_at[a][i] = box.min[a] + (box.max[a] - box.min[a]) * static_cast<float>(i) / static_cast<float>(nbins);
    const int last = nbins - 1;
    // Lanes within 1e-3 of a bin of an inner plane (1 … nbins-1), far more than rounding.
    const F4 inner_lo = splat(0.5f), inner_hi = splat(static_cast<float>(nbins) - 0.5f), half = splat(0.5f);
    const auto near_plane = [&](F4 u) {
      const F4 nearest = __builtin_convertvector(__builtin_convertvector(u + half, I4), F4);
      const F4 d = u - nearest;
      return (u > inner_lo) & (u < inner_hi) & (d < splat(1e-3f)) & (d > splat(-1e-3f));
    };
    for (size_t k = 0; k < n; ++k) {
      const float* p = &refs[k].box.min.x;
      F4 v0, v1;
      std::memcpy(&v0, p, sizeof v0);
      std::memcpy(&v1, p + 2, sizeof v1);
      const F4 u0 = (v0 - off0) * sc0, u1 = (v1 - off1) * sc1;  // in bins; plane i at i
      F4 t0 = u0 < zero ? zero : u0, t1 = u1 < zero ? zero : u1;
      t0 = top < t0 ? top : t0;
      t1 = top < t1 ? top : t1;
      const I4 b0 = __builtin_convertvector(t0, I4), b1 = __builtin_convertvector(t1, I4);
      // Only a face within rounding of an inner plane can land in the wrong bin (one on the
      // node's own faces, as every clipped reference has, lands right): most references
      // take their bins as they are, the few near a plane are corrected below.
      const I4 near = (near_plane(u0) | near_plane(u1));
      if (!(near[0] | near[1] | near[2] | near[3])) {
        ++starts[0][b0[0]], ++starts[1][b0[1]], ++starts[2][b0[2]];
        ++ends[0][b1[1]], ++ends[1][b1[2]], ++ends[2][b1[3]];
        continue;
      }
      const int first[3] = {b0[0], b0[1], b0[2]}, end[3] = {b1[1], b1[2], b1[3]};
      for (int a = 0; a < 3; ++a) {
        const float lo = p[a], hi = p[3 + a];
        const float* const plane = plane_at[a];
        int s = first[a], e = end[a];
        if (lo == hi) {  // in a plane: below it
          while (s > 0 && lo <= plane[s]) --s;
          while (s < last && lo > plane[s + 1]) ++s;
        } else {
          while (s > 0 && lo < plane[s]) --s;
          while (s < last && lo >= plane[s + 1]) ++s;
        }
        while (e > 0 && hi <= plane[e]) --e;
        while (e < last && hi > plane[e + 1]) ++e;
        ++starts[a][s];
        ++ends[a][e];
      }
    }

    // The SAH of the planes four at a time, a plane per lane. The counts fit the int lanes:
    // build_kdtree refuses more than INT_MAX references, and a node holds at most as many
    // references as its parent (clipping adds references to the tree, never to a node).
    constexpr int kMaxPlanes = (kMaxBins + 3) / 4 * 4;
    const SahEval sah(box, opt_);
    const F4 fbins = splat(static_cast<float>(nbins));
    const int planes = nbins - 1;
    Split best;
    for (int axis = 0; axis < 3; ++axis) {
      const float lo = box.min[axis], extent = box.max[axis] - lo;
      if (!(extent > 0.0f)) continue;
      // Plane i lies between bins i-1 and i: a reference whose start bin is below i has
      // a part below the plane; one whose end bin is at or above i, a part above.
      alignas(16) int nbs[kMaxPlanes], nas[kMaxPlanes];
      alignas(16) float costs[kMaxPlanes], poss[kMaxPlanes];
      int nb = 0, na = static_cast<int>(n);
      for (int i = 1; i <= planes; ++i) {
        nb += static_cast<int>(starts[axis][i - 1]);
        na -= static_cast<int>(ends[axis][i - 1]);
        nbs[i - 1] = nb;
        nas[i - 1] = na;
      }
      for (int i = planes; i % 4 != 0; ++i) nbs[i] = nas[i] = 0;
      const F4 lo_v = splat(lo), extent_v = splat(extent);
      for (int i = 0; i < planes; i += 4) {
        const F4 fi = {static_cast<float>(i + 1), static_cast<float>(i + 2), static_cast<float>(i + 3),
                       static_cast<float>(i + 4)};
        const F4 pos = lo_v + extent_v * fi / fbins;
        F4 pb, pa;
        sah.child_probabilities(axis, pos, pb, pa);
        I4 nbi, nai;
        std::memcpy(&nbi, nbs + i, sizeof nbi);
        std::memcpy(&nai, nas + i, sizeof nai);
        const I4 zi = {0, 0, 0, 0};
        const F4 fnb = __builtin_convertvector(nbi, F4), fna = __builtin_convertvector(nai, F4);
        const F4 cost = sah.cost(pb, pa, fnb, fna, (nbi == zi) | (nai == zi));
        std::memcpy(costs + i, &cost, sizeof cost);
        std::memcpy(poss + i, &pos, sizeof pos);
      }
      for (int i = 0; i < planes; ++i)
        if (costs[i] < best.cost) best = {axis, poss[i], costs[i], Side::kBelow};
    }
    return best;
  }

  // Wald & Havran's sweep over sorted events: at equal positions, ends come before planar
  // events before starts, so the counts at each candidate are exact.
  Split find_exact(const Bounds3& box, const Ref* refs, size_t n) const {
    enum : uint32_t { kEnd = 0, kPlanar = 1, kStart = 2 };
    // An event is one 64-bit key: the position's bits made to sort as unsigned integers
    // (±0 alike, as they compare equal), the type, the event's index (keeping the sort
    // stable, like std::sort's insertion sort of a few events); its position is kept aside.
    const auto key = [](float pos, uint32_t type, size_t index) {
      const float canonical = pos + 0.0f;  // -0 → +0
      uint32_t u;
      std::memcpy(&u, &canonical, sizeof u);
      u = (u & 0x80000000u) ? ~u : (u | 0x80000000u);
      return (uint64_t(u) << 32) | (uint64_t(type) << 30) | uint64_t(index);
    };
    const SahEval sah(box, opt_);
    Split best;
    thread_local std::vector<uint64_t> keys;  // reused: small nodes are many
    thread_local std::vector<float> positions;
    if (2 * n >= (size_t(1) << 30)) throw Error("too many references for an exact sweep");
    keys.resize(2 * n);
    positions.resize(2 * n);
    for (int axis = 0; axis < 3; ++axis) {
      const float box_lo = box.min[axis], box_hi = box.max[axis];
      if (!(box_hi > box_lo)) continue;
      uint64_t* const ev = keys.data();
      float* const at = positions.data();
      size_t m = 0;
      for (size_t k = 0; k < n; ++k) {
        const float* const b = &refs[k].box.min.x;
        const float lo = b[axis], hi = b[3 + axis];
        if (lo == hi) {
          at[m] = lo;
          ev[m] = key(lo, kPlanar, m);
          ++m;
        } else {
          at[m] = lo;
          ev[m] = key(lo, kStart, m);
          ++m;
          at[m] = hi;
          ev[m] = key(hi, kEnd, m);
          ++m;
        }
      }
      // Insertion sort for the usual dozen events (the keys are distinct: any sort gives
      // the same order).
      if (m > 32) {
        std::sort(ev, ev + m);
      } else {
        for (size_t i = 1; i < m; ++i) {
          const uint64_t e = ev[i];
          size_t j = i;
          for (; j > 0 && e < ev[j - 1]; --j) ev[j] = ev[j - 1];
          ev[j] = e;
        }
      }
      size_t nb = 0, na = n;
      for (size_t i = 0; i < m;) {
        const float pos = at[ev[i] & 0x3FFFFFFFu];
        const uint64_t group = (ev[i] >> 32) << 2;  // the position's class, type bits clear
        size_t ends = 0, planar = 0, starts = 0;
        for (; i < m && (ev[i] >> 30) == (group | kEnd); ++i) ++ends;
        for (; i < m && (ev[i] >> 30) == (group | kPlanar); ++i) ++planar;
        for (; i < m && (ev[i] >> 30) == (group | kStart); ++i) ++starts;
        na -= planar + ends;
        if (pos > box_lo && pos < box_hi) {
          float cost_below, cost_above;
          sah.planar_pair(axis, pos, nb, na, planar, cost_below, cost_above);
          const float cost = std::min(cost_below, cost_above);
          if (cost < best.cost)
            best = {axis, pos, cost, cost_below <= cost_above ? Side::kBelow : Side::kAbove};
        }
        nb += starts + planar;
      }
    }
    return best;
  }

  void make_leaf(Output& out, const Bounds3& box, const Ref* refs, size_t n, int depth) const {
    if (n >= (size_t(1) << 30))
      throw Error("a kd-tree leaf of " + std::to_string(n) + " primitives: more than a node can count (2^30)");
    out.nodes.push_back(zk_make_leaf(static_cast<zk_u32>(out.leaf_primitives.size()), static_cast<zk_u32>(n)));
    for (size_t i = 0; i < n; ++i) out.leaf_primitives.push_back(refs[i].prim);
    ++out.leaves;
    if (n == 0) ++out.empty_leaves;
    out.depth = std::max(out.depth, depth);
    out.sah_area_cost += opt_.intersect_cost * static_cast<double>(n) * box.surface_area();
  }

  // A straddling reference's bounds in both children: a triangle clipped exactly (perfect
  // splits, clip_triangle.h); a sphere's box cut to the child, or nothing when the sphere
  // does not reach into it.
  //
  // Clipping rounds: a triangle that touches a child within rounding error of its faces
  // might be clipped away although a ray could still meet it there. Clipping to the box
  // grown by a few ulps of the scene keeps such slivers (a few more references, no misses);
  // the result is then cut to the child's part of the reference's box.
  void clip_reference(const Ref& r, const Bounds3& below, const Bounds3& above, Bounds3& bb, Bounds3& ab) const {
    if (r.prim < mesh_.triangle_count()) {
      const BoxV rb = kd::to_v(r.box);
      const BoxV below_box = kd::intersect(rb, kd::to_v(below)), above_box = kd::intersect(rb, kd::to_v(above));
      const F4 margin = splat(clip_margin_);
      BoxV bv, av;
      kd::clip_triangle_pair(tris_[r.prim], {below_box.lo - margin, below_box.hi + margin},
                         {above_box.lo - margin, above_box.hi + margin}, bv, av);
      bb = kd::to_bounds(kd::is_empty(bv) ? bv : kd::intersect(bv, below_box));
      ab = kd::to_bounds(kd::is_empty(av) ? av : kd::intersect(av, above_box));
      return;
    }
    const Bounds3 below_box = intersect(r.box, below), above_box = intersect(r.box, above);
    const Sphere3& s = spheres_[r.prim - mesh_.triangle_count()];
    const float reach = s.radius + clip_margin_;
    const Vec3 nb = glm::clamp(s.center, below.min, below.max), na = glm::clamp(s.center, above.min, above.max);
    bb = glm::dot(nb - s.center, nb - s.center) <= reach * reach ? below_box : Bounds3{};
    ab = glm::dot(na - s.center, na - s.center) <= reach * reach ? above_box : Bounds3{};
  }

  const Mesh& mesh_;
  const TriVerts* tris_;
  const std::vector<Sphere3>& spheres_;
  const KdBuildOptions& opt_;
  const int max_depth_;
  const int parallel_depth_;
  const float clip_margin_;
};

}  // namespace

KdTree build_kdtree(const Mesh& mesh, const KdBuildOptions& options) {
  static const std::vector<Sphere3> kNoSpheres;
  return build_kdtree(mesh, kNoSpheres, options);
}

KdTree build_kdtree(const Mesh& mesh, const std::vector<Sphere3>& spheres, const KdBuildOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  KdTree tree;
  // One reference per primitive at the root, and no node holds more references than its
  // parent: clipping sends a straddling reference to both children, so it adds references
  // to the tree but each child gets at most one of each of its parent's. At most INT_MAX
  // primitives thus keep every node's counts within the 32-bit int lanes of the binned SAH
  // (find_binned), and the ids below ZK_MISS.
  static_assert(size_t(INT_MAX) < size_t(ZK_MISS), "primitive ids must stay below ZK_MISS");
  if (mesh.triangle_count() + spheres.size() > size_t(INT_MAX))
    throw Error("too many primitives for a kd-tree: " + std::to_string(mesh.triangle_count() + spheres.size()) +
                " (at most 2^31 - 1, the binned SAH counts references in 32-bit ints)");

  // References for every primitive that can be hit: triangles (ids 0 … T-1), spheres (T …).
  std::vector<Ref> refs;
  refs.reserve(mesh.triangle_count() + spheres.size());
  std::vector<TriVerts> tris(mesh.triangle_count());
  for (size_t i = 0; i < mesh.triangle_count(); ++i) {
    const Vec3 a = mesh.vertex(i, 0), b = mesh.vertex(i, 1), c = mesh.vertex(i, 2);
    tris[i] = {{a, b, c}};
    if (is_degenerate(a, b, c)) continue;
    Bounds3 box;
    box.extend(a);
    box.extend(b);
    box.extend(c);
    refs.push_back({box, static_cast<uint32_t>(i), 0});
    tree.bounds.extend(box);
  }
  for (size_t i = 0; i < spheres.size(); ++i) {
    const Sphere3& s = spheres[i];
    if (!(s.radius > 0.0f) || !is_finite(s.center) || !std::isfinite(s.radius)) continue;  // nothing to hit
    Bounds3 box;
    box.min = s.center - Vec3(s.radius);
    box.max = s.center + Vec3(s.radius);
    refs.push_back({box, static_cast<uint32_t>(mesh.triangle_count() + i), 0});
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
  {
    Scratch scratch;
    Builder(mesh, tris.data(), spheres, options, max_depth, parallel_depth, clip_margin)
        .build(out, scratch, tree.bounds, refs.data(), refs.size(), 0, 0);
  }
  ZK_ASSERT(out.depth <= ZK_KD_MAX_DEPTH, "kd-tree deeper than the device traversal stack");
  // The 8-byte node keeps child indices and leaf counts in 30 bits, leaf offsets in 32.
  if (out.nodes.size() >= (size_t(1) << 30) || out.leaf_primitives.size() >= (size_t(1) << 32))
    throw Error("the kd-tree over " + std::to_string(n) + " primitives would have " + std::to_string(out.nodes.size()) +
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

}  // namespace zrak
