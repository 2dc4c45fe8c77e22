// Scene + trees → the Dev* arrays the device reads: every record the kernels get is made
// here, except the acceleration structures' own nodes and primitive records, which accel/
// builds in the device layout directly so that its host traversal walks the very bytes
// the device gets (docs/architecture.md, "Device records").
#pragma once

#include <vector>

#include "host/accel/instances.h"
#include "host/accel/kdtree.h"
#include "host/accel/ray_sets.h"
#include "host/scene/mesh.h"
#include "host/scene/scene.h"
#include "host/scene/scene_geometry.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

// What the device reads: one record per leaf entry, in the tree's leaf order, each with its
// triangle id in b.w. A leaf's triangles then lie side by side, one load each, no index list.
std::vector<DevPrimitive> flatten_leaf_primitives(const std::vector<DevPrimitive>& by_id, const KdTree& tree);

DevKdInfo flatten_kd_info(const KdTree& tree);

// Every sub-scene's tree in one node buffer and one leaf-record buffer, and where each
// starts. Sub-scene s's primitives are numbered after those of sub-scenes 0 … s-1 (prim_base),
// its triangles after theirs (tri_base), its spheres after theirs (sphere_base): the
// renderer's per-primitive shading arrays are concatenated in the same order.
struct DevSubScenes {
  struct Span {
    uint32_t node_base = 0, leaf_base = 0, prim_base = 0, tri_base = 0, sphere_base = 0;
    uint32_t triangle_count = 0, primitive_count = 0;
    Bounds3 bounds;
  };
  std::vector<DevKdNode> nodes;
  std::vector<DevPrimitive> leaves;
  std::vector<Span> spans;
  size_t node_count = 0, leaf_count = 0;  // of all sub-scenes together
};
DevSubScenes flatten_sub_scenes(const std::vector<SubSceneAccel>& subs);

// The same in two steps, for writing straight into mapped device memory: the spans and
// counts alone (nodes and leaves left empty), then every record where they say, on all of
// the kd-tree builder's threads. nodes: layout.node_count records, leaves: layout.leaf_count.
DevSubScenes layout_sub_scenes(const std::vector<SubSceneAccel>& subs);
void write_sub_scene_records(const std::vector<SubSceneAccel>& subs, const DevSubScenes& layout, DevKdNode* nodes,
                             DevPrimitive* leaves);

// The instance records, in the given order; id_base numbers every instanced primitive.
// Throws Error for a transform check_instance_transform() refuses or more than 2^32 - 1 ids.
std::vector<DevInstance> flatten_instances(const DevSubScenes& subs, const std::vector<InstancePlacement>& instances);

// Every texture in one float buffer, with a descriptor each (same order as `textures`).
struct DevTextureSet {
  std::vector<DevTexture> descriptors;
  std::vector<float> texels;
};
DevTextureSet flatten_textures(const std::vector<Texture>& textures);

// One DevMaterial per material, same order; texture indices as in Scene::textures.
std::vector<DevMaterial> flatten_materials(const std::vector<Material>& materials);

// One DevLight per light, same order. Throws InputError naming `source` (the scene's file)
// for a disk light without a normal.
std::vector<DevLight> flatten_lights(const std::vector<Light>& lights, const std::string& source);

// What shade_surface reads about a hit primitive: every geometry's (the static geometry's,
// then each sub-scene's, as flatten_sub_scenes numbers them) vertices, triangles (their
// vertex indices rebased into the one vertex array), spheres and materials, concatenated.
struct DevShading {
  std::vector<zk_f4> positions, normals;  // per vertex, w = 0
  std::vector<Vec2> uvs;                  // per vertex, (0, 0) where a mesh has none
  std::vector<zk_f4> tangents;            // per vertex (xyz, w = handedness), 0 where a mesh has
                                          // none; empty when no mesh has any
  std::vector<glm::uvec4> triangles;      // vertex indices, w = 0
  std::vector<zk_f4> spheres;             // centre, w = radius
  std::vector<zk_u32> prim_material;      // per primitive: index into the materials
};
DevShading flatten_shading(const std::vector<SceneGeometry>& geometry);

// What a frame's stages share: the camera's image plane, the settings (samples at least 1,
// depth at least 0; jittered whenever a pixel has more than one sample or a progressive
// frame starts past sample 0), the scene's light and instance counts and its ray epsilon;
// the pixel spread angle that camera ray cones start with (texture level of detail).
DevFrame flatten_frame(const RenderSettings& settings, const PinholeCamera& camera, zk_u32 light_count,
                       zk_u32 instance_count, float ray_epsilon);

}  // namespace zrak
