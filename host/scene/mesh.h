// Triangle meshes and their loaders: PLY by zrak's own reader (ply_reader.h), any other file
// Assimp reads (OBJ, 3DS, glTF, …, in the importer's process: import_process.h) and zrak's
// raw `.tri` format (little-endian float32, 9 per triangle: v0 v1 v2; id = index).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "host/core/math.h"

namespace zrak {

// A sphere in some space (the world, or a sub-scene's): the kd-tree's other primitive.
struct Sphere3 {
  Vec3 center{0.0f};
  float radius = 1.0f;
};

struct Mesh {
  std::string source;                 // the file it was loaded from ("" when built in code)
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;          // per vertex; empty when the file has none (.tri)
  std::vector<Vec2> uvs;              // per vertex, as in the file (v = 0 at the image's bottom,
                                      // OpenGL style); empty when the file has none
  std::vector<Vec4> tangents;         // per vertex, for normal maps: xyz along +u, w = ±1 (the
                                      // bitangent, along +v, is w · (normal × tangent)); empty
                                      // when the file has none and none were computed
  std::vector<glm::uvec3> triangles;  // vertex indices; triangle id = index here

  // Zero-area triangles keep their id (so ids stay file positions) but are never hit:
  // the kd-tree leaves them out. Counted at load.
  size_t degenerate_count = 0;

  size_t triangle_count() const { return triangles.size(); }
  Vec3 vertex(size_t tri, int k) const { return positions[triangles[tri][k]]; }
  Bounds3 bounds() const;
};

// A triangle of zero area (or with coincident vertices): the cross product of two edges is 0
// relative to their lengths (sin of the angle between them <= 1e-6, computed in double).
bool is_degenerate(const Vec3& a, const Vec3& b, const Vec3& c);

// Counts degenerate triangles into mesh.degenerate_count and checks the mesh: indices in
// range, one normal/UV per vertex or none, every position and UV finite; throws
// InputError("FILE: vertex N (0-based) has a non-finite coordinate (x, y, z)") and the like.
// Normals that are non-finite or of (near) zero length are recomputed from the triangles,
// with a warning, rather than rejected: they carry no information the positions lack.
void validate_mesh(Mesh& mesh);

// Loads by extension: `.tri` raw, `.ply` by read_ply, anything else through Assimp (triangulated; per-vertex
// normals and UVs kept; smooth normals generated where the file has none). Every failure is
// a zrak::InputError naming the file: unreadable, malformed, no triangles, non-finite vertex.
Mesh load_mesh(const std::string& path);

// Per-vertex tangents from the texture coordinates (for normal maps, when a file has none):
// each triangle's dP/du and dP/dv, summed over the triangles that share a vertex, dP/du made
// normal to the vertex normal, w the side dP/dv lies on (Lengyel's method, as Assimp's
// CalcTangentSpace and MikkTSpace start from). A vertex without a usable direction gets 0.
// Vertices that have a tangent already (not 0: the file's) keep it. Needs normals and UVs;
// does nothing without them. (Not Assimp's CalcTangentSpace: its bitangents point along -v,
// the glTF importer's along +v, and the two could not be told apart after the import.)
void compute_tangents(Mesh& mesh);

Mesh load_tri(const std::string& path);
void save_tri(const std::string& path, const Mesh& mesh);

}  // namespace zrak
