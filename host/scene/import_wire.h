// Internal to host/scene and tools/zrak-import: what the model importer process (zrak-import,
// docs/architecture.md, "Importer isolation") and zrak share. The wire format between them,
// and the Assimp read both run (the child always, zrak itself with ZRAK_IMPORT_IN_PROCESS=1),
// so that the two ways read a file the same way. Header-only and zrak-free: zrak-import links
// Assimp and nothing else.
//
// Over a stream socket (the child's fd 3), one request at a time, little-endian like the host:
//   request:  u32 kRequestMagic, u32 Assimp post-processing flags, u32 Fault, u32 n, n bytes path
//   response: u32 Status, then sections, each u64 n and n bytes:
//             Status::scene: the scene as Assimp's assbin, then extras (encode_extras),
//                            then two doubles: ms reading the file, ms writing the assbin
//             Status::error: Assimp's error text (read_scene returned nullptr)
// A child that dies or stops answering is the parent's to report (host/scene/import_child.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace zrak::import_wire {

constexpr uint32_t kRequestMagic = 0x31494b5a;  // "ZKI1"
constexpr int kChildFd = 3;                     // the child's end of the socket
// The child's exit status when an allocation failed (its std::new_handler): the memory limit.
constexpr int kExitOutOfMemory = 86;
// Nothing zrak reads is this large; a bigger length is a garbled reply.
constexpr uint64_t kMaxSection = uint64_t(1) << 40;

// ZRAK_IMPORTER_TEST_FAULT: how the child misbehaves, on purpose, on one request.
enum class Fault : uint32_t { none = 0, segv = 1, abort = 2, hang = 3, oom = 4 };
enum class Status : uint32_t { scene = 0, error = 1 };

// --- The Assimp read ---------------------------------------------------------------------

// The primitive types a mesh's faces have (aiMesh::mPrimitiveTypes as it should be).
inline unsigned primitive_types_of(const aiMesh& mesh) {
  unsigned types = 0;
  if (mesh.mFaces == nullptr) return types;  // validation's to report
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const unsigned n = mesh.mFaces[f].mNumIndices;
    types |= n == 1 ? aiPrimitiveType_POINT
             : n == 2 ? aiPrimitiveType_LINE
             : n == 3 ? aiPrimitiveType_TRIANGLE
                      : aiPrimitiveType_POLYGON;
  }
  return types;
}

// Assimp's file access limited to one directory (ZRAK_READ_ROOT, set by `zrak render --root`):
// the model itself and whatever it names (an OBJ's MTL files, a glTF's buffers, …). A file
// outside is neither there nor opened, and remembered, so that the import then fails naming
// it instead of loading without it (Assimp only warns about a missing MTL file).
class RootedIOSystem : public Assimp::DefaultIOSystem {
 public:
  RootedIOSystem(std::string root, std::vector<std::string>* refused) : root_(std::move(root)), refused_(refused) {}
  bool Exists(const char* file) const override { return allowed(file) && DefaultIOSystem::Exists(file); }
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override {
    return allowed(file) ? DefaultIOSystem::Open(file, mode) : nullptr;
  }

 private:
  bool allowed(const char* file) const {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(file, ec), ec);
    auto pi = p.begin();
    for (auto ri = root_.begin(); ri != root_.end(); ++ri, ++pi)
      if (!ri->empty() && (pi == p.end() || *pi != *ri)) {
        refused_->push_back(file);
        return false;
      }
    return true;
  }
  std::filesystem::path root_;
  std::vector<std::string>* refused_;
};

// Reads `path` as Assimp's ReadFile(path, flags) does, with aiProcess_ValidateDataStructure
// run on the importer's output before the post-processing steps, so that malformed data is an
// error (its message names what is wrong) instead of a crash in a step or in zrak, which
// indexes meshes, faces, bones and materials as the scene says. Where a valid file fails
// validation for a reason of Assimp's own, the check is kept and the reason dealt with:
//   - no meshes at all (a file with only materials, or an empty scene): validation refuses
//     "aiScene::mNumMeshes is 0"; zrak says "contains no triangles" itself. It is skipped
//     there, and the one thing that could then be out of range, a node's mesh index, is
//     checked here instead.
//   - OBJ `f` lines of one or two vertices: Assimp's OBJ importer files them as polygons, and
//     validation refuses "aiMesh::mFaces[i] is a POINT but aiMesh::mPrimitiveTypes does not
//     report the POINT flag" (LINE likewise). The flags are corrected for validation and put
//     back after it, so that the steps see what they always saw (zrak skips faces that are
//     not triangles, SortByPType or not).
// nullptr: `error` says why (Assimp's message).
inline const aiScene* read_scene(Assimp::Importer& importer, const std::string& path, unsigned flags,
                                 std::string& error) {
  std::vector<std::string> refused;
  const char* root = std::getenv("ZRAK_READ_ROOT");
  if (root != nullptr && *root != '\0') importer.SetIOHandler(new RootedIOSystem(root, &refused));
  const aiScene* scene = importer.ReadFile(path, 0);
  if (root != nullptr && *root != '\0') importer.SetIOHandler(nullptr);  // back to the default
  if (!refused.empty()) {
    error = "it reads " + refused.front() + ", which is outside the directory scenes may read from (--root " +
            root + ")";
    return nullptr;
  }
  if (scene == nullptr) {
    error = importer.GetErrorString();
    return nullptr;
  }
  aiScene& raw = const_cast<aiScene&>(*scene);  // the importer's own scene: it may be changed
  if (raw.mNumMeshes == 0) {
    // Depth first, without recursion: a malformed file may nest deeply.
    std::vector<const aiNode*> todo;
    if (raw.mRootNode) todo.push_back(raw.mRootNode);
    while (!todo.empty()) {
      const aiNode* node = todo.back();
      todo.pop_back();
      if (node->mNumMeshes != 0) {
        error = std::string("Validation failed: node '") + node->mName.C_Str() +
                "' has meshes, but the scene has none";
        return nullptr;
      }
      for (unsigned c = 0; c < node->mNumChildren; ++c) todo.push_back(node->mChildren[c]);
    }
  } else {
    std::vector<unsigned> as_read(raw.mNumMeshes);
    for (unsigned m = 0; m < raw.mNumMeshes; ++m) {
      aiMesh& mesh = *raw.mMeshes[m];
      as_read[m] = mesh.mPrimitiveTypes;
      mesh.mPrimitiveTypes |= primitive_types_of(mesh);
    }
    scene = importer.ApplyPostProcessing(aiProcess_ValidateDataStructure);
    if (scene == nullptr) {
      error = importer.GetErrorString();
      return nullptr;
    }
    for (unsigned m = 0; m < raw.mNumMeshes; ++m) raw.mMeshes[m]->mPrimitiveTypes = as_read[m];
  }
  scene = importer.ApplyPostProcessing(flags);
  if (scene == nullptr) error = importer.GetErrorString();
  return scene;
}

// --- Byte buffers --------------------------------------------------------------------------

inline void put_u32(std::string& out, uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); }
inline void put_u64(std::string& out, uint64_t v) { out.append(reinterpret_cast<const char*>(&v), 8); }
inline void put_bytes(std::string& out, const char* data, size_t n) {
  put_u32(out, static_cast<uint32_t>(n));
  out.append(data, n);
}

// Reads from [at, end); false when the data runs out.
struct Reader {
  const char* at;
  const char* end;
  bool u32(uint32_t& v) {
    if (end - at < 4) return false;
    std::memcpy(&v, at, 4);
    at += 4;
    return true;
  }
  bool bytes(std::string& s) {
    uint32_t n = 0;
    if (!u32(n) || static_cast<size_t>(end - at) < n) return false;
    s.assign(at, n);
    at += n;
    return true;
  }
};

// --- What assbin does not carry ------------------------------------------------------------

// Assimp 5.2's assbin writes neither aiMesh::mName (host/anim/character_import.cpp names parts
// after it) nor aiTexture::mFilename (aiScene::GetEmbeddedTexture matches it): they travel
// beside it. Morph targets (aiMesh::mAnimMeshes, aiAnimation::mMorphMeshChannels), scene
// metadata, lights' positions and directions are not carried either; zrak reads none of them.
inline std::string encode_extras(const aiScene& scene) {
  std::string out;
  put_u32(out, scene.mNumMeshes);
  for (unsigned m = 0; m < scene.mNumMeshes; ++m)
    put_bytes(out, scene.mMeshes[m]->mName.data, scene.mMeshes[m]->mName.length);
  put_u32(out, scene.mNumTextures);
  for (unsigned t = 0; t < scene.mNumTextures; ++t)
    put_bytes(out, scene.mTextures[t]->mFilename.data, scene.mTextures[t]->mFilename.length);
  return out;
}

// Puts encode_extras' names back into the scene read from assbin; false when they do not fit it.
inline bool apply_extras(aiScene& scene, const char* data, size_t size) {
  Reader in{data, data + size};
  uint32_t n = 0;
  std::string s;
  if (!in.u32(n) || n != scene.mNumMeshes) return false;
  for (unsigned m = 0; m < n; ++m) {
    if (!in.bytes(s)) return false;
    scene.mMeshes[m]->mName.Set(s);
  }
  if (!in.u32(n) || n != scene.mNumTextures) return false;
  for (unsigned t = 0; t < n; ++t) {
    if (!in.bytes(s)) return false;
    scene.mTextures[t]->mFilename.Set(s);
  }
  return in.at == in.end;
}

// Metadata the assbin export cannot take: Assimp's scene copy (Exporter::Export copies the
// scene first) fails an ai_assert, i.e. aborts, on a nested aiMetadata (glTF extras, e.g.
// RobotExpressive.glb's "associations"); assbin writes no value for it anyway.
inline void drop_nested_metadata(aiMetadata*& meta) {
  if (meta == nullptr) return;
  unsigned keep = 0;
  for (unsigned i = 0; i < meta->mNumProperties; ++i)
    if (meta->mValues[i].mType < AI_AIMETADATA) ++keep;
  if (keep == meta->mNumProperties) return;
  aiMetadata* kept = aiMetadata::Alloc(keep);
  unsigned k = 0;
  for (unsigned i = 0; i < meta->mNumProperties; ++i) {
    if (meta->mValues[i].mType >= AI_AIMETADATA) continue;
    kept->mKeys[k] = meta->mKeys[i];
    kept->mValues[k] = meta->mValues[i];  // the value moves: the old entry no longer owns it
    meta->mValues[i].mData = nullptr;
    ++k;
  }
  delete meta;
  meta = kept;
}

inline void prepare_for_assbin(aiNode& node) {
  drop_nested_metadata(node.mMetaData);
  for (unsigned c = 0; c < node.mNumChildren; ++c) prepare_for_assbin(*node.mChildren[c]);
}

inline void prepare_for_assbin(aiScene& scene) {
  drop_nested_metadata(scene.mMetaData);
  if (scene.mRootNode) prepare_for_assbin(*scene.mRootNode);
}

}  // namespace zrak::import_wire
