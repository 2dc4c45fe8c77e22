// Moving content's two levels (docs/architecture.md, "Moving content") on the host: a
// sub-scene's acceleration (its own kd-tree over its primitives, in its own space, built once)
// and the top level, a BVH over the instances' world bounds rebuilt every frame.
//
//   std::vector<SubSceneAccel> subs = {build_sub_scene_accel(mesh, spheres), …};
//   std::vector<InstancePlacement> placed = {{0, world_from_object}, …};
//   Tlas tlas = build_tlas(instance_world_bounds(subs, placed));   // microseconds
//
// The top level is a binned-SAH BVH with one instance per leaf: instances are few (tens to
// thousands), a BVH over boxes is what they need, and leaves of one instance name it
// directly, so the instance array keeps its order and hit ids (DevInstance::id_base) stay
// the same from frame to frame.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "host/accel/kdtree.h"
#include "host/accel/primitive.h"
#include "host/core/math.h"
#include "host/scene/mesh.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

// A sub-scene as traversal sees it: primitive records by local id (its triangles, then its
// spheres) and the kd-tree over them.
struct SubSceneAccel {
  std::vector<DevPrimitive> primitives;
  uint32_t triangle_count = 0;
  KdTree tree;

  uint32_t primitive_count() const { return static_cast<uint32_t>(primitives.size()); }
};

SubSceneAccel build_sub_scene_accel(const Mesh& mesh, const std::vector<Sphere3>& spheres = {},
                                    const KdBuildOptions& options = {});

// An instance: which sub-scene, where (affine; non-uniform scale and mirroring allowed),
// and the material that overrides its primitives' own (ZK_NO_MATERIAL: none).
struct InstancePlacement {
  uint32_t sub_scene = 0;
  glm::mat4 world_from_object{1.0f};
  uint32_t material = ZK_NO_MATERIAL;
};

// Each instance's world bounds: its sub-scene's tree bounds, transformed.
std::vector<Bounds3> instance_world_bounds(const std::vector<SubSceneAccel>& subs,
                                           const std::vector<InstancePlacement>& instances);

struct Tlas {
  std::vector<DevTlasNode> nodes;  // root = 0; see DevTlasNode
  Bounds3 bounds;                  // of every instance
  int depth = 0;                   // deepest leaf (root = 0), at most ZK_TLAS_MAX_DEPTH
};

// Instances whose bounds are empty are left out (nothing in them can be hit).
Tlas build_tlas(const std::vector<Bounds3>& instance_bounds);

// Throws zrak::Error when `m` cannot place a sub-scene: not affine, singular, or not finite.
void check_instance_transform(const glm::mat4& m, const std::string& what);

}  // namespace zrak
