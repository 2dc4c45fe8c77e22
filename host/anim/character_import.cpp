// Characters through Assimp, clips from the file's own glTF samplers or a sidecar, and the
// rigid split of skinned meshes (character_import.h).
#include "host/anim/character_import.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <tuple>
#include <unordered_map>

#include <assimp/scene.h>

#include "host/anim/gltf_channels.h"
#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/scene/assimp_import.h"
#include "host/scene/json_document.h"
#include "host/scene/model_materials.h"

namespace zrak {
namespace {

namespace fs = std::filesystem;

constexpr double kAssimpDefaultTicksPerSecond = 25.0;  // Assimp: mTicksPerSecond 0 means 25

bool is_gltf(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".gltf" || ext == ".glb";
}

// MS3D's fixed header; Assimp reports a truncated body itself ("End of file … reached").
void check_ms3d_header(const std::string& path) {
  const std::vector<char> bytes = read_file(path);
  int32_t version = 0;
  if (bytes.size() >= 14) std::memcpy(&version, bytes.data() + 10, 4);
  if (bytes.size() < 14 || std::memcmp(bytes.data(), "MS3D000000", 10) != 0)
    throw InputError(path, "not a MilkShape 3D file: expected the header \"MS3D000000\"");
  if (version != 4)
    throw InputError(path, "MilkShape 3D version " + std::to_string(version) + ", expected 4");
}

LocalTransform decompose(const aiMatrix4x4& m) {
  aiVector3D s, t;
  aiQuaternion r;
  m.Decompose(s, r, t);
  LocalTransform l;
  l.translation = Vec3(t.x, t.y, t.z);
  l.rotation = glm::normalize(glm::quat(r.w, r.x, r.y, r.z));
  l.scale = Vec3(s.x, s.y, s.z);
  return l;
}

// The Assimp node tree as a Skeleton, depth first; `index` maps each aiNode to its node.
using NodeIndex = std::unordered_map<const aiNode*, int>;

void add_nodes(const aiNode& n, int parent, Skeleton& skeleton, NodeIndex& index) {
  const int self = static_cast<int>(skeleton.nodes.size());
  skeleton.nodes.push_back({n.mName.C_Str(), parent, decompose(n.mTransformation)});
  index[&n] = self;
  for (unsigned c = 0; c < n.mNumChildren; ++c) add_nodes(*n.mChildren[c], self, skeleton, index);
}

// Keys from a file Assimp read (MS3D, 3DS) are what the file said: their times must be
// finite and in order (a NaN or a step back once sent the key search past the last key) and
// their values finite, or the poses are NaN. `what` names the channel.
template <typename T>
void check_keys(const std::string& path, const std::string& what, const Track<T>& track) {
  for (size_t i = 0; i < track.times.size(); ++i)
    if (!std::isfinite(track.times[i]) || (i > 0 && track.times[i] < track.times[i - 1]))
      throw InputError(path, what + ": key " + std::to_string(i) + "'s time " + std::to_string(track.times[i]) +
                                 " is not finite or comes before the key ahead of it");
  for (const T& v : track.values)
    for (int c = 0; c < T::length(); ++c)
      if (!std::isfinite(v[c])) throw InputError(path, what + ": a key's value is not finite");
}

// An Assimp animation as a clip: ticks to seconds, every track linear.
Clip clip_from_assimp(const std::string& path, const aiAnimation& a, const Skeleton& skeleton, size_t number) {
  const double tps = a.mTicksPerSecond > 0.0 ? a.mTicksPerSecond : kAssimpDefaultTicksPerSecond;
  Clip clip;
  clip.name = a.mName.length ? a.mName.C_Str() : "animation " + std::to_string(number);
  clip.duration = std::max(0.0, a.mDuration / tps);
  for (unsigned i = 0; i < a.mNumChannels; ++i) {
    const aiNodeAnim& ch = *a.mChannels[i];
    NodeChannel c;
    c.node = skeleton.find(ch.mNodeName.C_Str());
    if (c.node < 0) continue;  // Assimp only names nodes it made; never seen in practice
    for (unsigned k = 0; k < ch.mNumPositionKeys; ++k) {
      const aiVectorKey& key = ch.mPositionKeys[k];
      c.translation.times.push_back(key.mTime / tps);
      c.translation.values.emplace_back(key.mValue.x, key.mValue.y, key.mValue.z);
    }
    for (unsigned k = 0; k < ch.mNumRotationKeys; ++k) {
      const aiQuatKey& key = ch.mRotationKeys[k];
      c.rotation.times.push_back(key.mTime / tps);
      c.rotation.values.emplace_back(key.mValue.w, key.mValue.x, key.mValue.y, key.mValue.z);
    }
    for (unsigned k = 0; k < ch.mNumScalingKeys; ++k) {
      const aiVectorKey& key = ch.mScalingKeys[k];
      c.scale.times.push_back(key.mTime / tps);
      c.scale.values.emplace_back(key.mValue.x, key.mValue.y, key.mValue.z);
    }
    const std::string what = "animation '" + clip.name + "', node '" + ch.mNodeName.C_Str() + "'";
    check_keys(path, what + " translation", c.translation);
    check_keys(path, what + " rotation", c.rotation);
    check_keys(path, what + " scale", c.scale);
    clip.channels.push_back(std::move(c));
  }
  return clip;
}

// glTF node index -> Skeleton index, walking the file's node tree beside Assimp's (which has
// the same shape: one root per scene root, or a synthetic root above several).
void map_gltf_node(const gltf::File& file, int gltf_node, const aiNode& ai, const NodeIndex& index,
                   std::vector<int>& out) {
  const nlohmann::json& node = file.doc.at("nodes").at(static_cast<size_t>(gltf_node));
  const nlohmann::json children = node.value("children", nlohmann::json::array());
  if (children.size() != ai.mNumChildren)
    throw InputError(file.path, "node " + std::to_string(gltf_node) +
                                    ": Assimp's node tree does not match the file's");
  out.at(static_cast<size_t>(gltf_node)) = index.at(&ai);
  for (size_t c = 0; c < children.size(); ++c)
    map_gltf_node(file, children[c].get<int>(), *ai.mChildren[c], index, out);
}

std::vector<Clip> gltf_clips(const gltf::File& file, const aiScene& ai, const NodeIndex& index) {
  std::vector<int> node_index(file.doc.value("nodes", nlohmann::json::array()).size(), -1);
  const std::vector<int> roots = gltf::scene_roots(file);
  try {
    if (roots.size() == 1) {
      map_gltf_node(file, roots[0], *ai.mRootNode, index, node_index);
    } else {
      if (roots.size() != ai.mRootNode->mNumChildren)
        throw InputError(file.path, "Assimp's root nodes do not match the file's scene");
      for (size_t r = 0; r < roots.size(); ++r)
        map_gltf_node(file, roots[r], *ai.mRootNode->mChildren[r], index, node_index);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.path, std::string("malformed glTF nodes: ") + e.what());
  }
  return gltf::read_clips(file, node_index);
}

// "<model>.clips.json" beside the model, when there is one: frame ranges of the take.
bool read_sidecar_clips(const std::string& model_path, std::vector<Clip>& clips) {
  const std::string path = model_path + ".clips.json";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  const auto doc = json_doc::parse_document(path);
  const json_doc::Node root{doc.get(), &doc->root, ""};
  root.expect_object({"frames_per_second", "clips"});
  const float fps = root.require("frames_per_second").number();
  if (!(fps > 0.0f)) root["frames_per_second"].fail("must be > 0");
  if (clips.empty()) root.fail("the model has no animation to cut clips from");
  const json_doc::Node list = root.require("clips");
  list.expect_array();
  std::vector<FrameRange> ranges;
  for (size_t i = 0; i < list.v->size(); ++i) {
    const json_doc::Node c = list.item(i);
    c.expect_object({"name", "frames"});
    const json_doc::Node frames = c.require("frames");
    if (!frames.v->is_array() || frames.v->size() != 2) frames.fail("expected [first, last]");
    const double first = frames.item(0).number(), last = frames.item(1).number();
    if (!(first <= last)) frames.fail("first frame after last");
    if (!c.require("name").v->is_string()) c["name"].fail("expected a string");
    ranges.push_back({c["name"].v->get<std::string>(), first, last});
  }
  clips = cut_clips(clips[0], ranges, fps);
  return true;
}

std::vector<Clip> load_clips(const std::string& path, const gltf::File* gltf_file,
                             const aiScene& ai, const Skeleton& skeleton, const NodeIndex& index) {
  std::vector<Clip> clips;
  if (gltf_file) {
    clips = gltf_clips(*gltf_file, ai, index);
  } else {
    for (unsigned a = 0; a < ai.mNumAnimations; ++a)
      clips.push_back(clip_from_assimp(path, *ai.mAnimations[a], skeleton, a));
  }
  read_sidecar_clips(path, clips);
  return clips;
}

bool has_bones(const aiScene& ai) {
  for (unsigned m = 0; m < ai.mNumMeshes; ++m)
    if (ai.mMeshes[m]->mNumBones > 0) return true;
  return false;
}

// --- Rigid split ------------------------------------------------------------------------

// Triangles of one source mesh going to one node, with the transform into that node's space.
struct PartMesh {
  std::string name;
  aiMatrix4x4 node_from_mesh;  // the bone's offset matrix, or identity
  Mesh mesh;
  std::unordered_map<unsigned, unsigned> vertex;  // source vertex -> mesh vertex
  std::vector<uint32_t> assimp_material;          // per triangle
};

void add_triangle(PartMesh& part, const aiMesh& am, const aiFace& face) {
  aiMatrix3x3 normal_from_mesh(part.node_from_mesh);
  normal_from_mesh.Inverse().Transpose();
  glm::uvec3 tri;
  for (int k = 0; k < 3; ++k) {
    const unsigned v = face.mIndices[k];
    auto [it, is_new] = part.vertex.emplace(v, static_cast<unsigned>(part.mesh.positions.size()));
    tri[k] = it->second;
    if (!is_new) continue;
    const aiVector3D p = part.node_from_mesh * am.mVertices[v];
    part.mesh.positions.emplace_back(p.x, p.y, p.z);
    const aiVector3D n = am.HasNormals() ? normal_from_mesh * am.mNormals[v] : aiVector3D(0.0f);
    part.mesh.normals.emplace_back(n.x, n.y, n.z);
    if (am.HasTextureCoords(0))
      part.mesh.uvs.emplace_back(am.mTextureCoords[0][v].x, am.mTextureCoords[0][v].y);
  }
  part.mesh.triangles.push_back(tri);
  part.assimp_material.push_back(am.mMaterialIndex);
}

// Per vertex of `am`: (bone number in am, weight) pairs.
std::vector<std::vector<std::pair<unsigned, float>>> vertex_weights(const aiMesh& am) {
  std::vector<std::vector<std::pair<unsigned, float>>> w(am.mNumVertices);
  for (unsigned b = 0; b < am.mNumBones; ++b)
    for (unsigned i = 0; i < am.mBones[b]->mNumWeights; ++i) {
      const aiVertexWeight& vw = am.mBones[b]->mWeights[i];
      if (vw.mVertexId < am.mNumVertices && vw.mWeight > 0.0f) w[vw.mVertexId].emplace_back(b, vw.mWeight);
    }
  return w;
}

// The bone (number in am) with the largest total weight over the face's vertices; -1 if none.
int dominant_bone(const aiFace& face, const std::vector<std::vector<std::pair<unsigned, float>>>& w,
                  const std::vector<int>& bone_node) {
  std::map<unsigned, float> total;
  for (int k = 0; k < 3; ++k)
    for (const auto& [bone, weight] : w[face.mIndices[k]]) total[bone] += weight;
  int best = -1;
  for (const auto& [bone, sum] : total) {
    const bool better = best < 0 || sum > total[best] ||
                        (sum == total[best] && bone_node[bone] < bone_node[best]);
    if (better) best = static_cast<int>(bone);
  }
  return best;
}

using PartKey = std::tuple<int, unsigned, int>;  // node, source mesh, bone number (-1: none)

void split_mesh(const std::string& path, const aiScene& ai, unsigned m, int host_node,
                const Skeleton& skeleton, std::map<PartKey, PartMesh>& out) {
  const aiMesh& am = *ai.mMeshes[m];
  if (!(am.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) return;
  std::vector<int> bone_node(am.mNumBones);
  for (unsigned b = 0; b < am.mNumBones; ++b) {
    bone_node[b] = skeleton.find(am.mBones[b]->mName.C_Str());
    if (bone_node[b] < 0)
      throw InputError(path, std::string("bone '") + am.mBones[b]->mName.C_Str() + "' has no node");
  }
  const auto weights = vertex_weights(am);
  for (unsigned f = 0; f < am.mNumFaces; ++f) {
    const aiFace& face = am.mFaces[f];
    if (face.mNumIndices != 3) continue;
    const int bone = am.mNumBones ? dominant_bone(face, weights, bone_node) : -1;
    const int node = bone < 0 ? host_node : bone_node[bone];
    auto [it, is_new] = out.try_emplace(PartKey{node, m, bone});
    if (is_new) {
      it->second.name = skeleton.nodes[node].name + ":" + (am.mName.length ? am.mName.C_Str() : "mesh " + std::to_string(m));
      if (bone >= 0) it->second.node_from_mesh = am.mBones[bone]->mOffsetMatrix;
    }
    add_triangle(it->second, am, face);
  }
}

glm::mat4 to_glm(const aiMatrix4x4& m) {
  glm::mat4 out;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[c][r] = m[r][c];  // Assimp is row-major, glm m[column][row]
  return out;
}

// A skinned mesh kept whole (Skinning::kSmooth): its vertices in mesh space and their weights.
SkinnedMesh make_skin(const std::string& path, const aiMesh& am, unsigned m, int host_node,
                      const Skeleton& skeleton, std::vector<uint32_t>& assimp_material) {
  SkinnedMesh skin;
  skin.name = skeleton.nodes[host_node].name + ":" + (am.mName.length ? am.mName.C_Str() : "mesh " + std::to_string(m));
  skin.host_node = host_node;
  for (unsigned b = 0; b < am.mNumBones; ++b) {
    skin.bone_node.push_back(skeleton.find(am.mBones[b]->mName.C_Str()));
    if (skin.bone_node.back() < 0)
      throw InputError(path, std::string("bone '") + am.mBones[b]->mName.C_Str() + "' has no node");
    skin.bone_offset.push_back(to_glm(am.mBones[b]->mOffsetMatrix));
  }
  const auto weights = vertex_weights(am);
  skin.first_influence.push_back(0);
  for (unsigned v = 0; v < am.mNumVertices; ++v) {
    skin.bind.positions.emplace_back(am.mVertices[v].x, am.mVertices[v].y, am.mVertices[v].z);
    skin.bind.normals.push_back(am.HasNormals() ? Vec3(am.mNormals[v].x, am.mNormals[v].y, am.mNormals[v].z)
                                                : Vec3(0.0f));
    if (am.HasTextureCoords(0)) skin.bind.uvs.emplace_back(am.mTextureCoords[0][v].x, am.mTextureCoords[0][v].y);
    float total = 0.0f;
    for (const auto& [bone, w] : weights[v]) total += w;
    for (const auto& [bone, w] : weights[v]) skin.influences.emplace_back(bone, w / total);
    skin.first_influence.push_back(static_cast<uint32_t>(skin.influences.size()));
  }
  for (unsigned f = 0; f < am.mNumFaces; ++f) {
    const aiFace& face = am.mFaces[f];
    if (face.mNumIndices != 3) continue;
    skin.bind.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
    assimp_material.push_back(am.mMaterialIndex);
  }
  skin.bind.source = path;
  validate_mesh(skin.bind);
  return skin;
}

// Every mesh of every node, split (kRigid; kSmooth: the skinned ones kept whole as skins);
// then grouped per node with the scene's materials.
CharacterParts make_parts(const std::string& path, const aiScene& ai, const Skeleton& skeleton,
                          const NodeIndex& index, Scene& scene, Skinning skinning) {
  std::map<PartKey, PartMesh> pieces;
  std::vector<SkinnedMesh> skins;
  std::vector<uint32_t> skin_material;  // Assimp's, per skin triangle
  // In node order (the index is a hash map): the parts and skins come out the same every run.
  std::vector<std::pair<int, const aiNode*>> nodes;
  for (const auto& [node, number] : index) nodes.emplace_back(number, node);
  std::sort(nodes.begin(), nodes.end());
  for (const auto& [number, node] : nodes)
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const unsigned m = node->mMeshes[i];
      const aiMesh& am = *ai.mMeshes[m];
      if (skinning == Skinning::kSmooth && am.mNumBones > 0 && (am.mPrimitiveTypes & aiPrimitiveType_TRIANGLE))
        skins.push_back(make_skin(path, am, m, number, skeleton, skin_material));
      else
        split_mesh(path, ai, m, number, skeleton, pieces);
    }

  std::vector<uint32_t> assimp_material = skin_material;
  for (const auto& [key, piece] : pieces)
    assimp_material.insert(assimp_material.end(), piece.assimp_material.begin(), piece.assimp_material.end());
  if (assimp_material.empty()) throw InputError(path, "contains no triangles");
  const std::vector<uint32_t> all_material = append_model_materials(path, ai, assimp_material, scene);
  size_t skin_triangle = 0;
  for (SkinnedMesh& skin : skins) {
    const size_t n = skin.bind.triangle_count();
    skin.triangle_material.assign(all_material.begin() + skin_triangle, all_material.begin() + skin_triangle + n);
    skin_triangle += n;
  }
  const std::vector<uint32_t> material(all_material.begin() + skin_triangle, all_material.end());

  CharacterParts parts;
  size_t next_triangle = 0;
  for (auto& [key, piece] : pieces) {
    const int node = std::get<0>(key);
    if (parts.part_node.empty() || parts.part_node.back() != node) {
      parts.parts.push_back(SubScene{skeleton.nodes[node].name, {}, {}});
      parts.part_node.push_back(node);
    }
    MeshObject object;
    object.name = piece.name;
    object.mesh = std::move(piece.mesh);
    object.mesh.source = path;
    validate_mesh(object.mesh);
    const size_t n = object.mesh.triangle_count();
    object.triangle_material.assign(material.begin() + next_triangle, material.begin() + next_triangle + n);
    next_triangle += n;
    parts.parts.back().meshes.push_back(std::move(object));
  }
  parts.skins = std::move(skins);
  return parts;
}

}  // namespace

std::vector<Clip> cut_clips(const Clip& take, const std::vector<FrameRange>& ranges,
                            double frames_per_second) {
  std::vector<Clip> clips;
  for (const FrameRange& r : ranges) {
    Clip c = take;
    c.name = r.name;
    c.start = take.start + r.first / frames_per_second;
    c.duration = (r.last - r.first) / frames_per_second;
    clips.push_back(std::move(c));
  }
  return clips;
}

Skinning parse_skinning(const std::string& name) {
  if (name == "rigid") return Skinning::kRigid;
  if (name == "smooth") return Skinning::kSmooth;
  throw Error("skinning '" + name + "': expected rigid or smooth");
}

void SkinnedMesh::skin(const std::vector<glm::mat4>& pose, Mesh& out) const {
  // Per bone: M_i and its normal matrix, once.
  std::vector<glm::mat4> m(bone_node.size());
  std::vector<glm::mat3> n(bone_node.size());
  for (size_t b = 0; b < bone_node.size(); ++b) {
    m[b] = pose.at(static_cast<size_t>(bone_node[b])) * bone_offset[b];
    n[b] = glm::transpose(glm::inverse(glm::mat3(m[b])));
  }
  const glm::mat4& host = pose.at(static_cast<size_t>(host_node));
  const glm::mat3 host_normal = glm::transpose(glm::inverse(glm::mat3(host)));
  const size_t count = bind.positions.size();
  out.positions.resize(count);
  out.normals.resize(count);
  for (size_t v = 0; v < count; ++v) {
    const Vec4 p(bind.positions[v], 1.0f);
    const Vec3& nv = bind.normals[v];
    Vec3 sp(0.0f), sn(0.0f);
    const uint32_t begin = first_influence[v], end = first_influence[v + 1];
    if (begin == end) {
      sp = Vec3(host * p);
      sn = host_normal * nv;
    } else {
      for (uint32_t i = begin; i < end; ++i) {
        const auto& [bone, w] = influences[i];
        sp += w * Vec3(m[bone] * p);
        sn += w * (n[bone] * nv);
      }
    }
    out.positions[v] = sp;
    const float len = glm::length(sn);
    out.normals[v] = len > 0.0f ? sn / len : Vec3(0.0f);
  }
}

Character load_character(const std::string& path, Scene& scene, CharacterParts* parts, Skinning skinning) {
  if (lower_extension(path) == ".ms3d") check_ms3d_header(path);
  std::optional<gltf::File> gltf_file;  // read (and checked) before Assimp sees the file
  if (is_gltf(path)) gltf_file = gltf::read_file(path);
  const assimp_import::File file = assimp_import::read(path, /*pretransform=*/false);
  const aiScene& ai = *file.scene;
  if (ai.mRootNode == nullptr) throw InputError(path, "has no node tree");

  Character character;
  NodeIndex index;
  add_nodes(*ai.mRootNode, -1, character.skeleton, index);
  character.clips = load_clips(path, gltf_file ? &*gltf_file : nullptr, ai, character.skeleton, index);
  if (character.clips.empty() && !has_bones(ai))
    throw InputError(path, "has neither animation nor skinned mesh: expected a character (a skeleton with clips)");
  if (parts) *parts = make_parts(path, ai, character.skeleton, index, scene, skinning);
  return character;
}

}  // namespace zrak
