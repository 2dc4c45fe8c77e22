// glTF 2.0 files read directly: GLB container, buffers, accessors and animation samplers
// (gltf_channels.h). Only what animation needs; meshes and materials come through Assimp.
#include "host/anim/gltf_channels.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/scene/gltf_check.h"

namespace zrak::gltf {
namespace {

using json = nlohmann::json;

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;

uint32_t u32_at(const std::vector<char>& bytes, size_t offset) {
  uint32_t v = 0;
  std::memcpy(&v, bytes.data() + offset, 4);
  return v;  // GLB is little-endian, as is every host zrak runs on
}

json parse_json(const std::string& path, const char* begin, const char* end) {
  try {
    return json::parse(begin, end);
  } catch (const json::exception& e) {
    throw InputError(path, std::string("the glTF JSON does not parse: ") + e.what());
  }
}

// GLB: 12-byte header, then chunks of (length, type, bytes), JSON first.
File read_glb(const std::string& path, const std::vector<char>& bytes) {
  const auto truncated = [&](const std::string& what) {
    return InputError(path, "truncated or malformed GLB: " + what + " (the file has " +
                                std::to_string(bytes.size()) + " bytes)");
  };
  if (bytes.size() < 20) throw truncated("shorter than a GLB header and chunk header");
  if (u32_at(bytes, 0) != kGlbMagic) throw InputError(path, "not a GLB file (no 'glTF' magic)");
  if (u32_at(bytes, 4) != 2) throw InputError(path, "GLB version " + std::to_string(u32_at(bytes, 4)) + ", expected 2");
  const uint32_t length = u32_at(bytes, 8);
  if (length != bytes.size()) throw truncated("the header says " + std::to_string(length) + " bytes");

  File file{path, {}, {}};
  std::vector<uint8_t> bin;
  size_t at = 12;
  for (int chunk = 0; at + 8 <= bytes.size(); ++chunk) {
    const uint64_t size = u32_at(bytes, at), type = u32_at(bytes, at + 4);
    if (at + 8 + size > bytes.size()) throw truncated("chunk " + std::to_string(chunk) + " runs past the end");
    const char* data = bytes.data() + at + 8;
    if (chunk == 0 && type != kChunkJson) throw InputError(path, "GLB's first chunk is not JSON");
    if (chunk == 0) file.doc = parse_json(path, data, data + size);
    if (chunk == 1 && type == kChunkBin) bin.assign(data, data + size);
    at += 8 + size;
  }
  if (file.doc.is_null()) throw truncated("no JSON chunk");
  file.buffers.push_back(std::move(bin));  // buffer 0 when it has no uri; replaced otherwise
  return file;
}

std::vector<uint8_t> decode_base64(const std::string& path, const std::string& text) {
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else if (c == '=') break;
    else throw InputError(path, "a buffer's base64 data URI has the character '" + std::string(1, c) + "'");
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<uint8_t>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

std::vector<uint8_t> read_buffer(const File& file, const json& buffer, size_t index) {
  const std::string uri = buffer.value("uri", std::string());
  if (uri.empty()) {
    if (index != 0) throw InputError(file.path, "buffer " + std::to_string(index) + " has no uri");
    return file.buffers.empty() ? std::vector<uint8_t>() : file.buffers[0];
  }
  if (uri.rfind("data:", 0) == 0) {
    const size_t comma = uri.find(";base64,");
    if (comma == std::string::npos) throw InputError(file.path, "buffer " + std::to_string(index) + ": data URI is not base64");
    return decode_base64(file.path, uri.substr(comma + 8));
  }
  check_gltf_uri(file.path, "buffer", index, uri);  // no URL, no absolute path, a file that is there
  const std::string p = (std::filesystem::path(file.path).parent_path() / uri).string();
  const std::vector<char> bytes = zrak::read_file(p);
  return std::vector<uint8_t>(bytes.begin(), bytes.end());
}

void load_buffers(File& file) {
  std::vector<std::vector<uint8_t>> buffers;
  const json& list = file.doc.value("buffers", json::array());
  for (size_t i = 0; i < list.size(); ++i) {
    buffers.push_back(read_buffer(file, list[i], i));
    const uint64_t declared = list[i].at("byteLength").get<uint64_t>();
    if (buffers.back().size() < declared)
      throw InputError(file.path, "buffer " + std::to_string(i) + " has " +
                                      std::to_string(buffers.back().size()) +
                                      " bytes, its byteLength says " + std::to_string(declared));
  }
  file.buffers = std::move(buffers);
}

int components_of(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  return 0;  // other types never hold animation data
}

// One component at `p` as float: float32, or a normalised integer (allowed for rotations).
float component(const uint8_t* p, int type) {
  switch (type) {
    case 5126: { float f; std::memcpy(&f, p, 4); return f; }
    case 5120: return std::max(static_cast<int8_t>(*p) / 127.0f, -1.0f);
    case 5121: return *p / 255.0f;
    case 5122: { int16_t v; std::memcpy(&v, p, 2); return std::max(v / 32767.0f, -1.0f); }
    default: { uint16_t v; std::memcpy(&v, p, 2); return v / 65535.0f; }  // 5123
  }
}

int component_size(int type) { return type == 5126 ? 4 : (type == 5120 || type == 5121 ? 1 : 2); }

// Accessor `index` as count × components floats, bounds-checked against its view and buffer.
std::vector<float> read_accessor(const File& file, size_t index, int components) {
  const json& acc = file.doc.at("accessors").at(index);
  const std::string what = "accessor " + std::to_string(index);
  const int type = acc.at("componentType").get<int>();
  if (components_of(acc.at("type").get<std::string>()) != components || (type < 5120 || type > 5126 || type == 5124 || type == 5125))
    throw InputError(file.path, what + ": expected " + std::to_string(components) +
                                    " float or normalised components per element");
  if (acc.contains("sparse")) throw InputError(file.path, what + ": sparse animation data is not supported");
  const size_t count = acc.at("count").get<size_t>();
  // Checked before anything is allocated: a declared count is only as good as the bytes behind
  // it (fuzz_gltf: a 300-byte file asking for 10^11 floats).
  if (!acc.contains("bufferView") || count == 0) {  // glTF: all zeros
    constexpr size_t kMaxZeroFloats = size_t(1) << 24;
    if (count > kMaxZeroFloats / static_cast<size_t>(components))
      throw InputError(file.path, what + ": " + std::to_string(count) + " elements without a bufferView");
    return std::vector<float>(count * static_cast<size_t>(components), 0.0f);
  }

  const json& view = file.doc.at("bufferViews").at(acc.at("bufferView").get<size_t>());
  const size_t buffer = view.at("buffer").get<size_t>();
  const size_t elem = static_cast<size_t>(component_size(type) * components);
  const size_t stride = view.value("byteStride", size_t{0}) ? view.value("byteStride", size_t{0}) : elem;
  const size_t view_offset = view.value("byteOffset", size_t{0}), view_length = view.at("byteLength").get<size_t>();
  const size_t acc_offset = acc.value("byteOffset", size_t{0});
  // The view inside its buffer, the accessor's count × stride inside the view; no sum or
  // product that could wrap around.
  const bool fits = buffer < file.buffers.size() && view_offset <= file.buffers[buffer].size() &&
                    view_length <= file.buffers[buffer].size() - view_offset && acc_offset <= view_length &&
                    elem <= view_length - acc_offset && count - 1 <= (view_length - acc_offset - elem) / stride;
  if (!fits) throw InputError(file.path, what + " reaches past the end of its buffer view or buffer");
  std::vector<float> out(count * static_cast<size_t>(components), 0.0f);
  const uint8_t* base = file.buffers[buffer].data() + view_offset + acc_offset;
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < components; ++c)
      out[i * components + c] = component(base + i * stride + c * component_size(type), type);
  return out;
}

Interpolation interpolation_of(const File& file, const std::string& name) {
  if (name == "STEP") return Interpolation::kStep;
  if (name == "LINEAR") return Interpolation::kLinear;
  if (name == "CUBICSPLINE") return Interpolation::kCubicSpline;
  throw InputError(file.path, "unknown animation interpolation '" + name + "'");
}

// A sampler's keys as a track of T (Vec3 or quat, `components` floats each).
template <typename T>
Track<T> read_track(const File& file, const json& sampler, int components, const std::string& what) {
  Track<T> track;
  track.mode = interpolation_of(file, sampler.value("interpolation", std::string("LINEAR")));
  for (float t : read_accessor(file, sampler.at("input").get<size_t>(), 1)) track.times.push_back(t);
  const std::vector<float> v = read_accessor(file, sampler.at("output").get<size_t>(), components);
  const size_t per_key = track.mode == Interpolation::kCubicSpline ? 3 : 1;
  if (track.times.empty() || v.size() != track.times.size() * per_key * components)
    throw InputError(file.path, what + ": " + std::to_string(track.times.size()) + " key times but " +
                                    std::to_string(v.size() / components) + " output values");
  for (size_t i = 0; i < track.times.size(); ++i)
    if (!std::isfinite(track.times[i]) || (i > 0 && !(track.times[i] > track.times[i - 1])))
      throw InputError(file.path, what + ": key times must be finite and strictly increasing");
  for (float x : v)
    if (!std::isfinite(x)) throw InputError(file.path, what + ": a key value is not finite");
  for (size_t i = 0; i < v.size(); i += components) {
    if constexpr (std::is_same_v<T, Vec3>) track.values.emplace_back(v[i], v[i + 1], v[i + 2]);
    else track.values.emplace_back(v[i + 3], v[i], v[i + 1], v[i + 2]);  // glTF: x y z w
  }
  return track;
}

Clip read_clip(const File& file, const json& anim, size_t index, const std::vector<int>& node_index) {
  Clip clip;
  clip.name = anim.value("name", std::string());
  if (clip.name.empty()) clip.name = "animation " + std::to_string(index);
  std::map<int, NodeChannel> by_node;
  const json& samplers = anim.at("samplers");
  for (const json& ch : anim.at("channels")) {
    const json& target = ch.at("target");
    const std::string path = target.at("path").get<std::string>();
    if (path == "weights" || !target.contains("node")) continue;  // morph targets: not modelled
    const size_t node = target.at("node").get<size_t>();
    if (node >= node_index.size()) throw InputError(file.path, "animation '" + clip.name + "' targets node " + std::to_string(node) + ", which does not exist");
    if (node_index[node] < 0) continue;  // a node outside the scene that is shown
    NodeChannel& c = by_node[node_index[node]];
    c.node = node_index[node];
    const json& sampler = samplers.at(ch.at("sampler").get<size_t>());
    const std::string what = "animation '" + clip.name + "', node " + std::to_string(node) + " " + path;
    if (path == "translation") c.translation = read_track<Vec3>(file, sampler, 3, what);
    else if (path == "scale") c.scale = read_track<Vec3>(file, sampler, 3, what);
    else if (path == "rotation") c.rotation = read_track<glm::quat>(file, sampler, 4, what);
    else throw InputError(file.path, what + ": unknown channel path");
    for (const auto* times : {&c.translation.times, &c.rotation.times, &c.scale.times})
      if (!times->empty()) clip.duration = std::max(clip.duration, times->back());
  }
  for (auto& [node, channel] : by_node) clip.channels.push_back(std::move(channel));
  return clip;
}

}  // namespace

File read_file(const std::string& path) {
  const std::vector<char> bytes = zrak::read_file(path);
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  try {
    File file = ext == ".glb" ? read_glb(path, bytes)
                              : File{path, parse_json(path, bytes.data(), bytes.data() + bytes.size()), {}};
    load_buffers(file);
    return file;
  } catch (const json::exception& e) {
    throw InputError(path, std::string("malformed glTF: ") + e.what());
  }
}

std::vector<int> scene_roots(const File& file) {
  const json& doc = file.doc;
  std::vector<int> roots;
  const size_t scene = doc.value("scene", size_t{0});
  if (doc.contains("scenes") && scene < doc["scenes"].size()) {
    for (const json& n : doc["scenes"][scene].value("nodes", json::array())) roots.push_back(n.get<int>());
    return roots;
  }
  const json& nodes = doc.value("nodes", json::array());
  std::vector<bool> is_child(nodes.size(), false);
  for (const json& n : nodes)
    for (const json& c : n.value("children", json::array())) is_child.at(c.get<size_t>()) = true;
  for (size_t i = 0; i < nodes.size(); ++i)
    if (!is_child[i]) roots.push_back(static_cast<int>(i));
  return roots;
}

std::vector<Clip> read_clips(const File& file, const std::vector<int>& node_index) {
  std::vector<Clip> clips;
  try {
    const json& anims = file.doc.value("animations", json::array());
    for (size_t i = 0; i < anims.size(); ++i) clips.push_back(read_clip(file, anims[i], i, node_index));
  } catch (const json::exception& e) {
    throw InputError(file.path, std::string("malformed glTF animation: ") + e.what());
  }
  return clips;
}

}  // namespace zrak::gltf
