// Geometry, textures and bookkeeping the demo scenes generate in code: a heightfield
// terrain, a tube along a helix, boxes, procedural textures, and helpers that put them into a
// Scene (materials, sub-scenes, instances) and count what a scene holds.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "host/core/math.h"
#include "host/scene/mesh.h"
#include "host/scene/scene.h"

namespace zrak::demo {

// A file the demos use: `relative` (to the project root, "scenes/…") as given when it exists
// from the working directory, else under the source tree zrak was built from.
std::string asset_path(const std::string& relative);

// An n × n grid of quads over [-size/2, size/2]² in x/z, y = height(x, z); two triangles per
// quad, shared vertices with smooth normals (area-weighted face normals), uv in [0, 1]² over
// the grid (u along +x, v along −z).
Mesh heightfield(int n, float size, const std::function<float(float, float)>& height);

// A tube of radius `tube_radius` around a helix of radius `radius` about +y, from y = 0 to
// `height` over `turns` turns: `segments` rings of `sides` vertices; u runs along the helix
// (0 … turns), v around the tube (0 … 1). Smooth normals.
Mesh helix_tube(float radius, float height, float turns, float tube_radius, int segments, int sides);

// An axis-aligned box centred on the origin with the given half extents: 12 triangles,
// flat normals, uv per face.
Mesh box(const Vec3& half);

// Area-weighted smooth vertex normals from the triangles.
void smooth_normals(Mesh& mesh);

// Two triangles per cell of a grid of (rows + 1) × (columns + 1) vertices, stored row by row
// from the mesh's first vertex: (a, b, d), (a, d, c) with b the next vertex in the row and c
// the one in the next row; `flip` reverses the winding.
void add_grid_triangles(Mesh& mesh, int rows, int columns, bool flip = false);

// A procedural texture: `texel(u, v)` in [0, 1]² (v = 0 at the bottom row) gives linear RGB.
Texture procedural_texture(const std::string& label, int width, int height, int channels,
                           const std::function<Vec3(float, float)>& texel);

// Smooth value noise in [0, 1] (a fixed lattice hash, bilinear-smoothstep), and a few octaves of it.
float value_noise(float x, float y, uint32_t seed);
float fbm(float x, float y, int octaves, uint32_t seed);

// Appends and returns the index.
uint32_t add_material(Scene& scene, Material m);
int add_texture(Scene& scene, Texture t);
uint32_t add_sub_scene(Scene& scene, SubScene s);
size_t add_instance(Scene& scene, const std::string& name, uint32_t sub_scene,
                    const glm::mat4& world_from_object = glm::mat4(1.0f), int material = -1);

// Clear glass: kt 0.9, ior 1.5, a little mirror (kr 0.08) and a sharp highlight of `ks`;
// `absorption` tints it with distance.
Material glass_material(float ks, const Vec3& absorption);

// A sub-scene of one sphere of `radius` at its origin, of `material`; returns its index.
uint32_t add_sphere_sub_scene(Scene& scene, const std::string& name, float radius, uint32_t material);

// A point light at `position`; made a rectangle (the app's light-type key) it is a
// side × side panel facing down (edge_u × edge_v = −y) with the settings' sample count.
Light panel_light(const std::string& name, const Vec3& color, const Vec3& position, float side);

// A MeshObject of one material.
MeshObject mesh_object(const std::string& name, Mesh mesh, uint32_t material,
                       const glm::mat4& world_from_object = glm::mat4(1.0f));

// Moves `src`'s materials (after its default) and textures into `dst`, rewriting texture and
// material indices; returns src's meshes (and spheres through `spheres`) pointing at dst's
// materials. `src.materials[i]` becomes `dst.materials[material_map[i]]`.
std::vector<MeshObject> merge_meshes(Scene& dst, Scene&& src, std::vector<Sphere>* spheres = nullptr,
                                     std::vector<uint32_t>* material_map = nullptr);

// The bounds of meshes with their world_from_object applied (then `m`).
Bounds3 mesh_bounds(const std::vector<MeshObject>& meshes, const glm::mat4& m = glm::mat4(1.0f));

// What a scene draws: triangles of the static meshes plus, per instance, its sub-scene's
// triangles (a sub-scene placed twice counts twice); spheres likewise.
struct SceneCounts {
  size_t triangles = 0, unique_triangles = 0, spheres = 0, instances = 0, sub_scenes = 0;
};
SceneCounts count_scene(const Scene& scene);

// Index of the instance named `name` in scene.instances; throws Error when there is none.
size_t find_instance(const Scene& scene, const std::string& name);

glm::mat4 translate(const Vec3& t);
glm::mat4 rotate_y(float radians);
glm::mat4 scale(float s);

// A camera at `eye` looking at `target` (world up +y).
Camera look_at(const Vec3& eye, const Vec3& target, float fov_y_degrees = 45.0f);

}  // namespace zrak::demo
