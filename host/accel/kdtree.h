// The SAH kd-tree: what a tree is and how to build and query one on the host.
//
//   Mesh mesh = load_mesh("bunny.ply");
//   KdTree tree = build_kdtree(mesh);                 // SAH, perfect splits, parallel
//   std::vector<DevPrimitive> tris = flatten_primitives(mesh);
//   DevHit hit = kd_closest(tree, tris.data(), ray);  // CPU reference traversal
//
// Tunables (KdBuildOptions):
//   traversal_cost, intersect_cost  SAH constants; a split must beat intersect_cost * N
//   empty_bonus                     cost discount for a split that cuts off empty space
//   max_depth                       0 = 8 + 1.3 log2(N), never above ZK_KD_MAX_DEPTH
//   exact_below                     nodes with fewer references sweep all exact split
//                                   candidates; bigger ones use binned SAH
//   bins                            bins per axis for the binned nodes
//   parallel                        build on all cores (the tree is the same either way)
//
// Nodes use the 8-byte device layout DevKdNode directly: the CPU reference then walks the
// very bytes the device gets, and flattening copies nothing
// (docs/architecture.md, "Device records").
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "host/accel/primitive.h"
#include "host/core/math.h"
#include "host/scene/mesh.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

struct KdBuildOptions {
  float traversal_cost = 1.0f;
  // Measured with `zrak bench` on the bunny, packet traversal on PoCL: fat leaves (≈7
  // triangles) beat deep trees, since a leaf's triangles are tested for 16 rays at once.
  float intersect_cost = 1.5f;
  float empty_bonus = 0.35f;
  int max_depth = 0;
  int exact_below = 8;
  int bins = 16;
  bool parallel = true;
};

struct KdBuildStats {
  size_t primitives = 0;       // triangles and spheres in the tree (degenerate ones left out)
  size_t nodes = 0;
  size_t leaves = 0;
  size_t empty_leaves = 0;
  size_t references = 0;       // leaf entries (a primitive in k leaves counts k times)
  int depth = 0;               // deepest leaf (root = 0)
  int max_depth = 0;           // the limit it was built under
  double mean_leaf_primitives = 0.0;  // over non-empty leaves
  double sah_cost = 0.0;       // expected cost of a random ray, in traversal_cost units
  double build_ms = 0.0;
};

struct KdTree {
  std::vector<DevKdNode> nodes;       // root = 0; below child = this + 1
  std::vector<zk_u32> leaf_primitives; // leaf entries: primitive ids
  Bounds3 bounds;                     // of the tree's primitives
  KdBuildStats stats;
};

KdTree build_kdtree(const Mesh& mesh, const KdBuildOptions& options = {});

// Over a mesh's triangles (ids 0 … T-1) and spheres (ids T …); spheres with a radius that is
// not positive are left out, like degenerate triangles.
KdTree build_kdtree(const Mesh& mesh, const std::vector<Sphere3>& spheres, const KdBuildOptions& options = {});

// The exact bounds of triangle (a, b, c) clipped to `box` (empty bounds when they miss):
// the "perfect split" clipping of Havran and Wald.
Bounds3 clip_triangle_bounds(const Vec3& a, const Vec3& b, const Vec3& c, const Bounds3& box);

std::string format_stats(const KdBuildStats& s);

// Runs job(0) … job(count-1) on the kd-tree builder's worker threads (one per core, the
// caller among them) and returns when all are done, rethrowing the first exception a job
// threw. Trees built inside the jobs share those threads: many small trees build side by
// side, and a big one still gets every core that is free.
void run_in_parallel(size_t count, const std::function<void(size_t)>& job);

// --- CPU reference traversal (kdtree_traverse.cpp) ----------------------------------------
// The same front-to-back stack traversal as kernels/lib/kdtree_traverse.cl, over the
// primitives indexed by id (flatten_primitives).
DevHit kd_closest(const KdTree& tree, const DevPrimitive* prims, const DevRay& ray);
bool kd_any(const KdTree& tree, const DevPrimitive* prims, const DevRay& ray);

// Every primitive, no tree: the reference the traversals are tested against.
DevHit brute_closest(const DevPrimitive* prims, size_t count, const DevRay& ray);

}  // namespace zrak
