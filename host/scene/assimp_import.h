// Internal to host/scene: the Assimp import that load_mesh (mesh.h), load_model (model.h) and
// load_obj_convention (obj_convention.h) share, so that all three read files the same way.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include "host/scene/mesh.h"

namespace zrak::assimp_import {

// An imported file; the importer owns the scene (meshes, materials, node names).
struct File {
  std::unique_ptr<Assimp::Importer> importer;
  const aiScene* scene = nullptr;
};

// Checks `path` as load_mesh does (readable, not empty, PLY structure) and reads it:
// triangulated, identical vertices joined, smooth normals where the file has none, points and
// lines split into parts of their own. With `pretransform`, node transforms are baked into the
// vertices and parts merged by material (Assimp's PreTransformVertices: node names are lost).
// Assimp runs in the importer process (import_process.h): its crashes, aborts, hangs and
// memory blow-ups are InputErrors naming the file, like its own errors.
File read(const std::string& path, bool pretransform);

// One aiMesh placed by a transform (the product of its nodes' transforms).
struct Part {
  unsigned mesh = 0;
  aiMatrix4x4 transform;  // identity by default
};

// Every aiMesh of the scene, untransformed (for a pretransformed read).
std::vector<Part> all_parts(const aiScene& scene);

// Concatenates the triangle parts (point and line parts skipped) into one Mesh named `path`;
// when `triangle_material` is given it receives each triangle's Assimp material index.
// Throws InputError(path, "contains no triangles") when none is left. Not validated.
Mesh merge_parts(const std::string& path, const aiScene& scene, const std::vector<Part>& parts,
                 std::vector<uint32_t>* triangle_material = nullptr);

// InputError when every triangle of a validated mesh is degenerate (load_mesh's rule).
void require_hittable(const Mesh& mesh);

}  // namespace zrak::assimp_import
