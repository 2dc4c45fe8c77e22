#include "host/accel/instances.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "host/core/check.h"
#include "host/accel/primitive.h"

namespace zrak {
namespace {

constexpr int kBins = 12;
// Below this depth the SAH chooses; deeper, a median split bounds the depth (64 levels hold
// 2^32 instances after 32 levels of anything).
constexpr int kSahDepth = 32;

struct TlasBuilder {
  const std::vector<Bounds3>& bounds;
  std::vector<uint32_t> order;  // instance indices, partitioned as the tree is built
  std::vector<Vec3> centroid;
  Tlas out;

  // Emits the node for order[begin, end) and its subtree; returns its index.
  uint32_t build(size_t begin, size_t end, int depth) {
    const uint32_t index = static_cast<uint32_t>(out.nodes.size());
    out.nodes.emplace_back();
    out.depth = std::max(out.depth, depth);
    Bounds3 box, cbox;
    for (size_t i = begin; i < end; ++i) box.extend(bounds[order[i]]), cbox.extend(centroid[order[i]]);
    DevTlasNode node{};
    node.bounds_min = {box.min.x, box.min.y, box.min.z, 0.0f};
    node.bounds_max = {box.max.x, box.max.y, box.max.z, 0.0f};
    if (end - begin == 1) {
      node.bounds_min.w = ZK_AS_FLOAT(order[begin]);
      node.bounds_max.w = ZK_AS_FLOAT(1u);
      out.nodes[index] = node;
      return index;
    }
    const size_t mid = split(begin, end, cbox, depth);
    build(begin, mid, depth + 1);
    node.bounds_min.w = ZK_AS_FLOAT(build(mid, end, depth + 1));
    out.nodes[index] = node;
    return index;
  }

  // Partitions order[begin, end) in two non-empty halves; returns where the second starts.
  size_t split(size_t begin, size_t end, const Bounds3& cbox, int depth) {
    const int axis = cbox.longest_axis();
    const float lo = cbox.min[axis], extent = cbox.max[axis] - cbox.min[axis];
    if (depth < kSahDepth && extent > 0.0f) {
      auto bin_of = [&](uint32_t i) {
        return std::min(kBins - 1, static_cast<int>(kBins * ((centroid[i][axis] - lo) / extent)));
      };
      Bounds3 bin_box[kBins];
      size_t bin_count[kBins] = {};
      for (size_t i = begin; i < end; ++i) {
        const int b = bin_of(order[i]);
        bin_box[b].extend(bounds[order[i]]);
        ++bin_count[b];
      }
      // Cost of cutting after bin k: area × count on each side (the SAH, constants dropped).
      float right_area[kBins];
      size_t right_count[kBins];
      Bounds3 acc;
      size_t n = 0;
      for (int k = kBins - 1; k > 0; --k) {
        acc.extend(bin_box[k]);
        n += bin_count[k];
        right_area[k] = acc.surface_area();
        right_count[k] = n;
      }
      Bounds3 left;
      size_t left_n = 0;
      float best_cost = INFINITY;
      int best = -1;
      for (int k = 0; k < kBins - 1; ++k) {
        left.extend(bin_box[k]);
        left_n += bin_count[k];
        if (left_n == 0 || right_count[k + 1] == 0) continue;
        const float cost = left.surface_area() * left_n + right_area[k + 1] * right_count[k + 1];
        if (cost < best_cost) best_cost = cost, best = k;
      }
      if (best >= 0) {
        const auto mid = std::partition(order.begin() + begin, order.begin() + end,
                                        [&](uint32_t i) { return bin_of(i) <= best; });
        return static_cast<size_t>(mid - order.begin());
      }
    }
    // All centroids in one bin (or too deep): halve by count along the axis.
    const size_t mid = begin + (end - begin) / 2;
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](uint32_t a, uint32_t b) { return centroid[a][axis] < centroid[b][axis]; });
    return mid;
  }
};

}  // namespace

SubSceneAccel build_sub_scene_accel(const Mesh& mesh, const std::vector<Sphere3>& spheres,
                                    const KdBuildOptions& options) {
  SubSceneAccel a;
  a.primitives = flatten_primitives(mesh, spheres);
  a.triangle_count = static_cast<uint32_t>(mesh.triangle_count());
  a.tree = build_kdtree(mesh, spheres, options);
  return a;
}

std::vector<Bounds3> instance_world_bounds(const std::vector<SubSceneAccel>& subs,
                                           const std::vector<InstancePlacement>& instances) {
  std::vector<Bounds3> out;
  out.reserve(instances.size());
  for (const InstancePlacement& p : instances) {
    ZK_ASSERT(p.sub_scene < subs.size(), "an instance of a sub-scene that does not exist");
    out.push_back(transform_bounds(subs[p.sub_scene].tree.bounds, p.world_from_object));
  }
  return out;
}

Tlas build_tlas(const std::vector<Bounds3>& instance_bounds) {
  TlasBuilder b{instance_bounds, {}, {}, {}};
  b.centroid.resize(instance_bounds.size());
  for (uint32_t i = 0; i < instance_bounds.size(); ++i) {
    if (instance_bounds[i].empty()) continue;
    b.order.push_back(i);
    b.centroid[i] = instance_bounds[i].center();
    b.out.bounds.extend(instance_bounds[i]);
  }
  if (b.order.empty()) {  // an empty root: min > max, nothing to hit
    DevTlasNode empty{};
    empty.bounds_min = {1.0f, 1.0f, 1.0f, 0.0f};
    empty.bounds_max = {-1.0f, -1.0f, -1.0f, 0.0f};
    b.out.nodes.push_back(empty);
    return b.out;
  }
  b.out.nodes.reserve(2 * b.order.size());
  b.build(0, b.order.size(), 0);
  ZK_ASSERT(b.out.depth <= ZK_TLAS_MAX_DEPTH, "the top-level BVH is deeper than the device's stack");
  return b.out;
}

void check_instance_transform(const glm::mat4& m, const std::string& what) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) throw Error(what + ": its transform has a value that is not a number");
  if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f)
    throw Error(what + ": its transform is not affine (a projective bottom row)");
  const float det = glm::determinant(glm::mat3(m));
  if (!(std::fabs(det) > 1e-12f)) throw Error(what + ": its transform is singular (determinant " +
                                              std::to_string(det) + ")");
}

}  // namespace zrak
