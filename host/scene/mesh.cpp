#include "host/scene/mesh.h"
#include "host/scene/assimp_import.h"
#include "host/scene/gltf_check.h"
#include "host/scene/import_process.h"
#include "host/scene/ply_reader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <assimp/postprocess.h>

#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/log.h"

namespace zrak {
namespace {

namespace fs = std::filesystem;

// Bytes of one `.tri` record: 3 vertices × 3 float32.
constexpr size_t kTriRecordBytes = 9 * sizeof(float);

// A normal shorter than this is unusable: normalising it on a device that flushes
// denormals to zero (most GPUs) would give NaN.
constexpr float kMinNormalLength2 = 1e-20f;

// A mesh built in code has no file; its errors still need a name.
std::string label(const Mesh& mesh) { return mesh.source.empty() ? "<mesh>" : mesh.source; }

std::string format_vec(const Vec3& v) {
  std::ostringstream s;
  s << '(' << v.x << ", " << v.y << ", " << v.z << ')';
  return s.str();
}

std::string format_vec(const Vec2& v) {
  std::ostringstream s;
  s << '(' << v.x << ", " << v.y << ')';
  return s.str();
}

// Assimp's own message for a missing file is "Unable to open file"; checking first gives the
// user the reason (no such file, a directory, permissions) in our words.
void require_readable_file(const std::string& path) {
  require_within_read_root(path);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw InputError(path, "cannot open file: no such file");
  if (fs::is_directory(st)) throw InputError(path, "cannot open file: it is a directory");
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw InputError(path, std::string("cannot open file: ") + std::strerror(errno));
}

bool file_is_empty(const std::string& path) {
  std::error_code ec;
  return fs::file_size(path, ec) == 0 && !ec;
}

// Little-endian float32 from 4 bytes, whatever the host's byte order.
float read_le_f32(const unsigned char* p) {
  const uint32_t bits = uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 |
                        uint32_t(p[3]) << 24;
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

void write_le_f32(float f, unsigned char* p) {
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(bits >> (8 * i));
}

// Gives every normal that cannot be normalised (non-finite or near zero length) the
// area-weighted mean of its triangles' geometric normals, which is what GenSmoothNormals
// would have produced from good data. Such normals come from files ("vn nan nan nan") and
// from Assimp itself (smoothing over zero-area triangles). Where even that mean vanishes
// (opposite faces cancelling) the vertex takes its largest triangle's normal; a vertex used
// only by degenerate triangles is never hit, so it gets an arbitrary unit normal (0, 0, 1).
size_t repair_normals(Mesh& mesh) {
  std::vector<size_t> bad;
  for (size_t i = 0; i < mesh.normals.size(); ++i) {
    const Vec3& n = mesh.normals[i];
    const float len2 = glm::dot(n, n);
    if (!is_finite(n) || !std::isfinite(len2) || len2 < kMinNormalLength2) bad.push_back(i);
  }
  if (bad.empty()) return 0;

  std::vector<DVec3> sum(mesh.positions.size(), DVec3(0.0));
  std::vector<DVec3> largest(mesh.positions.size(), DVec3(0.0));
  for (const glm::uvec3& t : mesh.triangles) {
    const DVec3 a(mesh.positions[t[0]]), b(mesh.positions[t[1]]), c(mesh.positions[t[2]]);
    const DVec3 n = glm::cross(b - a, c - a);  // length = twice the area: the weight
    for (int k = 0; k < 3; ++k) {
      sum[t[k]] += n;
      if (glm::dot(n, n) > glm::dot(largest[t[k]], largest[t[k]])) largest[t[k]] = n;
    }
  }
  for (size_t i : bad) {
    const DVec3& s = glm::dot(sum[i], sum[i]) > 0.0 ? sum[i] : largest[i];
    mesh.normals[i] = glm::dot(s, s) > 0.0 ? Vec3(glm::normalize(s)) : Vec3(0.0f, 0.0f, 1.0f);
  }
  return bad.size();
}

}  // namespace

namespace assimp_import {

File read(const std::string& path, bool pretransform) {
  require_readable_file(path);
  // Assimp rejects an empty file as "too small" (OBJ) or unknown; it simply has no triangles.
  if (file_is_empty(path)) throw InputError(path, "contains no triangles (the file is empty)");
  // PLY is zrak's own (ply_reader.h): Assimp 5.2 aborts or crashes on valid and malformed PLYs.
  if (lower_extension(path) == ".ply")
    throw InputError(path, "PLY files are read by zrak's PLY reader as meshes and models, not through Assimp "
                           "(a PLY has no skeleton or animation to be a character)");
  // Assimp fetches no URL and loads a glTF whose buffer it cannot open as an empty scene.
  check_gltf_references(path);

  // Not aiProcess_FindInvalidData: it would quietly drop NaN/inf that validate_mesh must report.
  // aiProcess_ValidateDataStructure runs first, where it does not refuse valid files
  // (import_wire.h's read_scene says where it would, and what is done there instead).
  // Not aiProcess_FindDegenerates or aiProcess_ImproveCacheLocality: they drop or reorder
  // triangles, and ids should follow the file as far as Assimp allows (PreTransformVertices
  // may still reorder whole parts, grouping them by material).
  unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                   aiProcess_GenSmoothNormals | aiProcess_SortByPType;
  if (pretransform) flags |= aiProcess_PreTransformVertices;
  // In the importer process (import_process.h): Assimp's crashes are not zrak's.
  return import_scene(path, flags);
}

std::vector<Part> all_parts(const aiScene& scene) {
  std::vector<Part> parts(scene.mNumMeshes);
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) parts[m].mesh = m;
  return parts;
}

Mesh merge_parts(const std::string& path, const aiScene& scene, const std::vector<Part>& parts,
                 std::vector<uint32_t>* triangle_material) {
  // Which parts carry UVs decides whether the merged mesh has any.
  bool any_uvs = false, any_tangents = false;
  for (const Part& part : parts) {
    const aiMesh* am = scene.mMeshes[part.mesh];
    if ((am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) && am->HasTextureCoords(0)) any_uvs = true;
    if ((am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) && am->HasTangentsAndBitangents()) any_tangents = true;
  }

  // Concatenate the triangle parts; SortByPType has split points and lines into parts of their own.
  Mesh mesh;
  mesh.source = path;
  for (const Part& part : parts) {
    const aiMesh* am = scene.mMeshes[part.mesh];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    // Normals go through the inverse transpose, so a non-uniform scale keeps them normal. The
    // identity is skipped so that a file's values arrive unchanged (1·x + 0 turns -0 into +0).
    const bool identity = part.transform.IsIdentity();
    aiMatrix3x3 normal_from_part(part.transform);
    normal_from_part.Inverse().Transpose();
    const aiMatrix3x3 linear(part.transform);
    const float mirror = linear.Determinant() < 0.0f ? -1.0f : 1.0f;
    const size_t base = mesh.positions.size();
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D p = identity ? am->mVertices[v] : part.transform * am->mVertices[v];
      mesh.positions.emplace_back(p.x, p.y, p.z);
      // GenSmoothNormals gives every triangle part normals; (0,0,0) would be repaired anyway.
      aiVector3D n(0.0f);
      if (am->HasNormals()) n = identity ? am->mNormals[v] : normal_from_part * am->mNormals[v];
      mesh.normals.emplace_back(n.x, n.y, n.z);
      if (any_uvs) {
        const aiVector3D uv = am->HasTextureCoords(0) ? am->mTextureCoords[0][v] : aiVector3D(0.0f);
        mesh.uvs.emplace_back(uv.x, uv.y);
      }
      if (any_tangents) {
        // Handedness from Assimp's bitangent (glTF's: w · (n × t)); a mirroring transform turns it.
        Vec4 t(0.0f);
        if (am->HasTangentsAndBitangents() && am->HasNormals()) {
          const aiVector3D tu = am->mTangents[v], b = am->mBitangents[v], n0 = am->mNormals[v];
          const aiVector3D tw = identity ? tu : linear * tu;
          const float side = ((n0 ^ tu) * b) < 0.0f ? -1.0f : 1.0f;
          t = Vec4(tw.x, tw.y, tw.z, side * mirror);
        }
        mesh.tangents.push_back(t);
      }
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      const auto b = static_cast<unsigned>(base);
      mesh.triangles.emplace_back(b + face.mIndices[0], b + face.mIndices[1], b + face.mIndices[2]);
      if (triangle_material) triangle_material->push_back(am->mMaterialIndex);
    }
  }
  if (mesh.triangles.empty()) throw InputError(path, "contains no triangles");
  return mesh;
}

void require_hittable(const Mesh& mesh) {
  if (mesh.degenerate_count == mesh.triangle_count())
    throw InputError(label(mesh), "all " + std::to_string(mesh.triangle_count()) +
                                      " triangles are degenerate (zero area): nothing can be hit");
}

}  // namespace assimp_import

void compute_tangents(Mesh& mesh) {
  const size_t nv = mesh.positions.size();
  if (mesh.uvs.size() != nv || mesh.normals.size() != nv) return;
  std::vector<DVec3> du(nv, DVec3(0.0)), dv(nv, DVec3(0.0));
  for (const glm::uvec3& t : mesh.triangles) {
    const DVec3 p0(mesh.positions[t[0]]), e1 = DVec3(mesh.positions[t[1]]) - p0, e2 = DVec3(mesh.positions[t[2]]) - p0;
    const glm::dvec2 uv0(mesh.uvs[t[0]]), a = glm::dvec2(mesh.uvs[t[1]]) - uv0, b = glm::dvec2(mesh.uvs[t[2]]) - uv0;
    const double det = a.x * b.y - b.x * a.y;
    if (!(std::fabs(det) > 0.0) || !std::isfinite(det)) continue;
    const DVec3 tu = (e1 * b.y - e2 * a.y) / det, tv = (e2 * a.x - e1 * b.x) / det;
    for (int k = 0; k < 3; ++k) du[t[k]] += tu, dv[t[k]] += tv;
  }
  if (mesh.tangents.size() != nv) mesh.tangents.assign(nv, Vec4(0.0f));
  for (size_t v = 0; v < nv; ++v) {
    if (mesh.tangents[v] != Vec4(0.0f)) continue;  // the file's
    const DVec3 n(mesh.normals[v]);
    const DVec3 t = du[v] - glm::dot(du[v], n) * n;
    const double len = glm::length(t);
    if (!(len > 0.0) || !std::isfinite(len)) continue;
    const double w = glm::dot(glm::cross(n, t), dv[v]) < 0.0 ? -1.0 : 1.0;
    mesh.tangents[v] = Vec4(Vec3(t / len), static_cast<float>(w));
  }
}

Bounds3 Mesh::bounds() const {
  // Over the triangles' vertices, not all positions: an unused vertex is not geometry.
  Bounds3 b;
  for (const glm::uvec3& t : triangles)
    for (int k = 0; k < 3; ++k) b.extend(positions[t[k]]);
  return b;
}

// Degenerate when the edges' cross product vanishes relative to the edges:
// |e1 × e2|² <= 1e-12 |e1|² |e2|², i.e. sin(angle between the edges) <= 1e-6. Vertices are
// float (relative precision ~6e-8), so a smaller angle is indistinguishable from collinear in
// the data, and Wald's precomputation would divide by a near-zero area. Coincident vertices
// give 0 <= 0. Computed in double so the products neither round nor underflow to zero.
bool is_degenerate(const Vec3& a, const Vec3& b, const Vec3& c) {
  const DVec3 e1 = DVec3(b) - DVec3(a), e2 = DVec3(c) - DVec3(a);
  const DVec3 n = glm::cross(e1, e2);
  const double n2 = glm::dot(n, n);
  if (!std::isfinite(n2)) return true;
  return n2 <= 1e-12 * glm::dot(e1, e1) * glm::dot(e2, e2);
}

void validate_mesh(Mesh& mesh) {
  const std::string name = label(mesh);
  const size_t nv = mesh.positions.size();
  if (!mesh.normals.empty() && mesh.normals.size() != nv)
    throw InputError(name, std::to_string(mesh.normals.size()) + " normals for " +
                               std::to_string(nv) + " vertices");
  if (!mesh.uvs.empty() && mesh.uvs.size() != nv)
    throw InputError(name, std::to_string(mesh.uvs.size()) + " texture coordinates for " +
                               std::to_string(nv) + " vertices");

  if (!mesh.tangents.empty() && mesh.tangents.size() != nv)
    throw InputError(name, std::to_string(mesh.tangents.size()) + " tangents for " +
                               std::to_string(nv) + " vertices");
  // A tangent that is not finite, or of no length, is none: that vertex is not normal-mapped.
  for (Vec4& t : mesh.tangents)
    if (!std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.z) || !(t.x * t.x + t.y * t.y + t.z * t.z > 0.0f))
      t = Vec4(0.0f);

  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] >= nv)
        throw InputError(name, "triangle " + std::to_string(t) + " uses vertex " +
                                   std::to_string(mesh.triangles[t][k]) + " but there are only " +
                                   std::to_string(nv) + " vertices");

  // Positions and UVs have no substitute: a NaN there is an error. Normals can be recomputed
  // from the positions, so bad ones are repaired (see repair_normals) with a warning.
  for (size_t i = 0; i < nv; ++i)
    if (!is_finite(mesh.positions[i]))
      throw InputError(name, "vertex " + std::to_string(i) + " (0-based) has a non-finite coordinate " +
                                 format_vec(mesh.positions[i]));
    else if (!within_coordinate_limit(mesh.positions[i]))
      throw InputError(name, "vertex " + std::to_string(i) + " (0-based) has a coordinate beyond ±1e18 " +
                                 format_vec(mesh.positions[i]) + " (zrak's limit: |x| <= 1e18)");
  for (size_t i = 0; i < mesh.uvs.size(); ++i)
    if (!std::isfinite(mesh.uvs[i].x) || !std::isfinite(mesh.uvs[i].y))
      throw InputError(name, "vertex " + std::to_string(i) +
                                 " (0-based) has a non-finite texture coordinate " +
                                 format_vec(mesh.uvs[i]));
  if (const size_t repaired = repair_normals(mesh))
    log_warn(name + ": recomputed " + std::to_string(repaired) +
             " vertex normals that were non-finite or zero length");

  mesh.degenerate_count = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    if (is_degenerate(mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2))) ++mesh.degenerate_count;
  log_debug(name + ": " + std::to_string(mesh.triangle_count()) + " triangles, " +
            std::to_string(mesh.degenerate_count) + " degenerate (never hit)");
}

Mesh load_mesh(const std::string& path) {
  Mesh mesh;
  if (lower_extension(path) == ".tri") {
    mesh = load_tri(path);
  } else if (lower_extension(path) == ".ply") {
    require_readable_file(path);
    mesh = read_ply(path);  // validated
  } else {
    const assimp_import::File file = assimp_import::read(path, /*pretransform=*/true);
    mesh = assimp_import::merge_parts(path, *file.scene, assimp_import::all_parts(*file.scene));
    validate_mesh(mesh);
  }
  assimp_import::require_hittable(mesh);
  return mesh;
}

Mesh load_tri(const std::string& path) {
  const std::vector<char> bytes = read_file(path);
  if (bytes.size() % kTriRecordBytes != 0)
    throw InputError(path, "size " + std::to_string(bytes.size()) +
                               " bytes is not a multiple of 36 (9 float32 per triangle)");
  if (bytes.empty()) throw InputError(path, "contains no triangles");

  // Three vertices of its own per triangle, never shared, so ids and order are the file's.
  const size_t n = bytes.size() / kTriRecordBytes;
  Mesh mesh;
  mesh.source = path;
  mesh.positions.reserve(3 * n);
  mesh.triangles.reserve(n);
  for (size_t t = 0; t < n; ++t) {
    const auto* rec = reinterpret_cast<const unsigned char*>(bytes.data()) + t * kTriRecordBytes;
    for (int k = 0; k < 3; ++k) {
      const Vec3 p(read_le_f32(rec + 12 * k), read_le_f32(rec + 12 * k + 4),
                   read_le_f32(rec + 12 * k + 8));
      if (!is_finite(p))
        throw InputError(path, "triangle " + std::to_string(t) + " vertex " + std::to_string(k) +
                                   " has a non-finite coordinate " + format_vec(p));
      mesh.positions.push_back(p);
    }
    const auto i = static_cast<unsigned>(3 * t);
    mesh.triangles.emplace_back(i, i + 1, i + 2);
  }
  validate_mesh(mesh);
  return mesh;
}

void save_tri(const std::string& path, const Mesh& mesh) {
  std::vector<unsigned char> bytes(mesh.triangle_count() * kTriRecordBytes);
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = mesh.vertex(t, k);
      for (int c = 0; c < 3; ++c) write_le_f32(p[c], bytes.data() + t * kTriRecordBytes + 12 * k + 4 * c);
    }
  write_file_atomic(path, bytes.data(), bytes.size());
}

}  // namespace zrak
