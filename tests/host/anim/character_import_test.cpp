// Characters loaded from real files (host/anim/character_import.h), checked against the files'
// own bytes read here independently: glTF samplers through the specification's formulas,
// MilkShape joints through the format's definition.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "host/anim/character_import.h"
#include "tests/support/input_error.h"
#include "tests/support/temp_dir.h"

namespace zrak {
namespace {

const std::string kData = ZRAK_TEST_DATA_DIR;
const std::string kScenes = std::string(ZRAK_SOURCE_DIR) + "/scenes/characters";
const std::string kInterpolation = kData + "/gltf-InterpolationTest/InterpolationTest.glb";
const std::string kFox = kData + "/gltf-Fox/Fox.glb";
const std::string kDwarf = kScenes + "/dwarf/dwarf1.ms3d";
const std::string kRobot = kScenes + "/robot-expressive/RobotExpressive.glb";

std::vector<char> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

template <typename T>
T at(const std::vector<char>& b, size_t& o) {
  T v;
  std::memcpy(&v, b.data() + o, sizeof(T));
  o += sizeof(T);
  return v;
}

// --- A GLB's animation samplers, read by hand (float accessors only, as these files have) ---

struct Glb {
  nlohmann::json doc;
  std::vector<char> bin;
  explicit Glb(const std::string& path) {
    const std::vector<char> b = bytes_of(path);
    size_t o = 12;
    const uint32_t json_len = at<uint32_t>(b, o);
    o += 4;
    doc = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + json_len);
    o += json_len + 8;
    bin.assign(b.begin() + static_cast<long>(o), b.end());
  }
  std::vector<float> floats(int accessor) const {
    const auto& a = doc["accessors"][accessor];
    const auto& v = doc["bufferViews"][a["bufferView"].get<int>()];
    const int n = a["count"].get<int>() * (a["type"] == "SCALAR" ? 1 : a["type"] == "VEC3" ? 3 : 4);
    std::vector<float> out(n);
    std::memcpy(out.data(), bin.data() + v.value("byteOffset", 0) + a.value("byteOffset", 0), 4 * n);
    return out;
  }
};

// The glTF specification's value of a sampler at t (Appendix C), from the raw keys.
std::vector<double> spec_value(const std::vector<float>& times, const std::vector<float>& out,
                               const std::string& mode, int n, double t) {
  size_t k = 0;
  while (k + 2 < times.size() && times[k + 1] <= t) ++k;
  const bool cubic = mode == "CUBICSPLINE";
  const auto v = [&](size_t key, int which, int c) {  // which: 0 in-tangent, 1 value, 2 out
    return static_cast<double>(cubic ? out[(3 * key + which) * n + c] : out[key * n + c]);
  };
  std::vector<double> r(n);
  const double td = times[k + 1] - times[k], s = (t - times[k]) / td;
  for (int c = 0; c < n; ++c) {
    if (mode == "STEP") r[c] = v(k, 1, c);
    else if (mode == "LINEAR") r[c] = (1 - s) * v(k, 1, c) + s * v(k + 1, 1, c);
    else
      r[c] = (2 * s * s * s - 3 * s * s + 1) * v(k, 1, c) + td * (s * s * s - 2 * s * s + s) * v(k, 2, c) +
             (-2 * s * s * s + 3 * s * s) * v(k + 1, 1, c) + td * (s * s * s - s * s) * v(k + 1, 0, c);
  }
  if (mode == "LINEAR" && n == 4) {  // slerp, shorter arc
    double d = 0;
    std::vector<double> a(4), b(4);
    for (int c = 0; c < 4; ++c) a[c] = v(k, 1, c), b[c] = v(k + 1, 1, c), d += a[c] * b[c];
    if (d < 0) for (double& x : b) x = -x, d = -d;
    const double th = std::acos(std::min(1.0, d));
    for (int c = 0; c < 4; ++c)
      r[c] = th < 1e-9 ? a[c] : (std::sin((1 - s) * th) * a[c] + std::sin(s * th) * b[c]) / std::sin(th);
  }
  if (n == 4) {
    double len = 0;
    for (double x : r) len += x * x;
    for (double& x : r) x /= std::sqrt(len);
  }
  return r;
}

// --- A MilkShape 3D file, read by hand ---

struct Ms3dJoint {
  std::string name, parent;
  glm::vec3 rotation, position;
  std::vector<std::pair<float, glm::vec3>> rot_keys, pos_keys;  // (seconds, value)
};

struct Ms3d {
  std::vector<glm::vec3> vertices;
  std::vector<std::array<uint16_t, 3>> triangles;
  float fps = 0;
  std::vector<Ms3dJoint> joints;

  explicit Ms3d(const std::string& path) {
    const std::vector<char> b = bytes_of(path);
    size_t o = 14;
    for (uint16_t i = 0, n = at<uint16_t>(b, o); i < n; ++i, o += 2) {
      o += 1;
      glm::vec3 p = at<glm::vec3>(b, o);
      vertices.push_back(p);
    }
    for (uint16_t i = 0, n = at<uint16_t>(b, o); i < n; ++i) {
      o += 2;
      triangles.push_back(at<std::array<uint16_t, 3>>(b, o));
      o += 36 + 24 + 2;
    }
    for (uint16_t i = 0, n = at<uint16_t>(b, o); i < n; ++i) {
      o += 33;
      o += 2 * at<uint16_t>(b, o) + 1;
    }
    o += 361 * at<uint16_t>(b, o);  // materials
    fps = at<float>(b, o);
    o += 8;
    for (uint16_t i = 0, n = at<uint16_t>(b, o); i < n; ++i) {
      Ms3dJoint j;
      j.name = std::string(b.data() + o + 1);
      j.parent = std::string(b.data() + o + 33);
      o += 65;
      j.rotation = at<glm::vec3>(b, o);
      j.position = at<glm::vec3>(b, o);
      const uint16_t nr = at<uint16_t>(b, o), np = at<uint16_t>(b, o);
      for (auto [keys, n] : {std::pair{&j.rot_keys, nr}, std::pair{&j.pos_keys, np}})
        for (int k = 0; k < n; ++k) {
          const float time = at<float>(b, o);
          keys->emplace_back(time, at<glm::vec3>(b, o));
        }
      joints.push_back(j);
    }
  }
};

// MilkShape's Euler angles: rotate about x, then y, then z (R = Rz Ry Rx).
glm::mat4 euler(const glm::vec3& a) {
  const glm::mat4 I(1.0f);
  return glm::rotate(I, a.z, {0, 0, 1}) * glm::rotate(I, a.y, {0, 1, 0}) * glm::rotate(I, a.x, {1, 0, 0});
}

// Linear key interpolation as MilkShape does it (slerp for rotations), held outside the keys.
glm::vec3 lerp_keys(const std::vector<std::pair<float, glm::vec3>>& keys, float t) {
  if (t <= keys.front().first) return keys.front().second;
  for (size_t k = 0; k + 1 < keys.size(); ++k)
    if (t < keys[k + 1].first) {
      const float s = (t - keys[k].first) / (keys[k + 1].first - keys[k].first);
      return glm::mix(keys[k].second, keys[k + 1].second, s);
    }
  return keys.back().second;
}
glm::quat slerp_keys(const std::vector<std::pair<float, glm::vec3>>& keys, float t) {
  const auto q = [&](size_t k) { return glm::quat_cast(glm::mat3(euler(keys[k].second))); };
  if (t <= keys.front().first) return q(0);
  for (size_t k = 0; k + 1 < keys.size(); ++k)
    if (t < keys[k + 1].first)
      return glm::slerp(q(k), q(k + 1), (t - keys[k].first) / (keys[k + 1].first - keys[k].first));
  return q(keys.size() - 1);
}

// Joint world matrices at file time t as the MilkShape SDK's viewer builds them:
// local = rest · key = T(position) R(rest) · T(key translation) R(key rotation).
std::map<std::string, glm::mat4> ms3d_world(const Ms3d& m, float t) {
  std::map<std::string, glm::mat4> world;
  for (const Ms3dJoint& j : m.joints) {  // MilkShape stores parents first
    const glm::mat4 rest = glm::translate(glm::mat4(1.0f), j.position) * euler(j.rotation);
    glm::mat4 key(1.0f);
    if (!j.pos_keys.empty()) key = glm::translate(key, lerp_keys(j.pos_keys, t));
    if (!j.rot_keys.empty()) key = key * glm::mat4_cast(slerp_keys(j.rot_keys, t));
    const glm::mat4 local = rest * key;
    world[j.name] = j.parent.empty() ? local : world.at(j.parent) * local;
  }
  return world;
}

float max_difference(const glm::mat4& a, const glm::mat4& b) {
  float d = 0;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  return d;
}

}  // namespace

TEST_CASE("InterpolationTest: every channel matches the glTF formulas at chosen times", "[anim]") {
  Scene scene;
  Character c = load_character(kInterpolation, scene);
  const Glb glb(kInterpolation);
  REQUIRE(c.clips.size() == glb.doc["animations"].size());
  for (const auto& anim : glb.doc["animations"]) {
    const auto& ch = anim["channels"][0];
    const auto& sampler = anim["samplers"][ch["sampler"].get<int>()];
    const std::string mode = sampler["interpolation"], path = ch["target"]["path"];
    const std::vector<float> times = glb.floats(sampler["input"]);
    const std::vector<float> out = glb.floats(sampler["output"]);
    const int node = c.skeleton.find(glb.doc["nodes"][ch["target"]["node"].get<int>()]["name"]);
    REQUIRE(node >= 0);
    c.play(anim["name"].get<std::string>());
    for (double s : {0.1, 0.5, 0.8})
      for (size_t k = 0; k + 1 < times.size(); ++k) {
        const double t = times[k] + s * (times[k + 1] - times[k]);
        INFO(anim["name"] << " at " << t << " s");
        const std::vector<double> want = spec_value(times, out, mode, path == "rotation" ? 4 : 3, t);
        const LocalTransform got = c.local_pose(t)[static_cast<size_t>(node)];
        if (path == "rotation") {  // glTF x y z w; q and -q are the same rotation
          const double dot = got.rotation.x * want[0] + got.rotation.y * want[1] +
                             got.rotation.z * want[2] + got.rotation.w * want[3];
          REQUIRE(std::abs(dot) == Approx(1.0).margin(1e-5));
        } else {
          const glm::vec3 v = path == "scale" ? got.scale : got.translation;
          for (int i = 0; i < 3; ++i) REQUIRE(v[i] == Approx(want[i]).margin(1e-4));
        }
      }
  }
}

TEST_CASE("RobotExpressive has its 14 named clips, Fox its 3", "[anim]") {
  Scene scene;
  const Character robot = load_character(kRobot, scene);
  std::vector<std::string> names;
  for (const Clip& clip : robot.clips) names.push_back(clip.name);
  REQUIRE(names == std::vector<std::string>{"Dance", "Death", "Idle", "Jump", "No", "Punch",
                                            "Running", "Sitting", "Standing", "ThumbsUp",
                                            "Walking", "WalkJump", "Wave", "Yes"});
  const Character fox = load_character(kFox, scene);
  REQUIRE(fox.clips.size() == 3);
  REQUIRE(fox.clips[0].name == "Survey");
  REQUIRE(fox.clips[1].name == "Walk");
  REQUIRE(fox.clips[2].name == "Run");
}

TEST_CASE("a clip loops seamlessly: pose at its duration equals the pose at 0", "[anim]") {
  Scene scene;
  Character fox = load_character(kFox, scene);
  fox.play("Walk");
  const Clip& walk = fox.clips[1];
  // The file's keys close the loop (last key = first key), so the clip's own end pose is its
  // start pose, and playback just before the wrap meets playback at 0.
  std::vector<LocalTransform> start = fox.skeleton.rest_pose(), end = start;
  walk.apply(0.0, start);
  walk.apply(walk.duration, end);
  const std::vector<glm::mat4> w0 = fox.skeleton.world(start), w1 = fox.skeleton.world(end);
  const std::vector<glm::mat4> before = fox.pose(walk.duration - 1e-4), wrapped = fox.pose(walk.duration);
  for (size_t n = 0; n < w0.size(); ++n) {
    INFO("node " << fox.skeleton.nodes[n].name);
    REQUIRE(max_difference(w0[n], w1[n]) <= 1e-3f);
    REQUIRE(max_difference(wrapped[n], w0[n]) <= 1e-6f);
    REQUIRE(max_difference(before[n], w0[n]) <= 0.05f);  // 0.1 ms before: nearly there
  }
}

TEST_CASE("MS3D dwarf: joint world matrices follow the file's keys", "[anim]") {
  Scene scene;
  Character dwarf = load_character(kDwarf, scene);
  const Ms3d file(kDwarf);
  REQUIRE(file.joints.size() == 46);
  REQUIRE(file.fps == 30.0f);
  dwarf.play("walk");  // frames 2-14 in dwarf1.ms3d.clips.json
  for (float frame : {2.0f, 5.0f, 7.5f, 13.0f}) {
    INFO("frame " << frame);
    const std::map<std::string, glm::mat4> want = ms3d_world(file, frame / file.fps);
    const std::vector<glm::mat4> got = dwarf.pose((frame - 2.0f) / 30.0f);
    for (const auto& [name, m] : want) {
      INFO("joint " << name);
      const int n = dwarf.skeleton.find(name);
      REQUIRE(n >= 0);
      REQUIRE(max_difference(got[static_cast<size_t>(n)], m) <= 1e-3f);
    }
  }
}

TEST_CASE("MS3D dwarf: the rigid split keeps every triangle once, in place at bind time", "[anim]") {
  Scene scene;
  CharacterParts parts;
  const Character dwarf = load_character(kDwarf, scene, &parts);
  const Ms3d file(kDwarf);
  REQUIRE(parts.parts.size() == parts.part_node.size());
  REQUIRE(parts.parts.size() > 10);

  // Bind pose = the joints' rest pose in MS3D; every part's triangles, placed by its node,
  // must be one of the file's triangles, each file triangle used exactly once.
  const std::vector<glm::mat4> rest = dwarf.skeleton.world(dwarf.skeleton.rest_pose());
  std::vector<bool> used(file.triangles.size(), false);
  size_t total = 0;
  for (size_t p = 0; p < parts.parts.size(); ++p)
    for (const MeshObject& o : parts.parts[p].meshes) {
      REQUIRE(o.triangle_material.size() == o.mesh.triangle_count());
      for (size_t t = 0; t < o.mesh.triangle_count(); ++t, ++total) {
        glm::vec3 v[3];
        for (int k = 0; k < 3; ++k)
          v[k] = glm::vec3(rest[static_cast<size_t>(parts.part_node[p])] * glm::vec4(o.mesh.vertex(t, k), 1));
        bool found = false;
        for (size_t f = 0; f < file.triangles.size() && !found; ++f) {
          if (used[f]) continue;
          float d = 0;
          for (int k = 0; k < 3; ++k) d = std::max(d, glm::length(v[k] - file.vertices[file.triangles[f][k]]));
          if (d <= 1e-4f) found = used[f] = true;
        }
        INFO("part " << parts.parts[p].name << " triangle " << t);
        REQUIRE(found);
      }
    }
  REQUIRE(total == file.triangles.size());
  REQUIRE(scene.materials.size() == 3);  // default + the dwarf's two (axe, body)
  REQUIRE(scene.textures.size() == 2);
}

TEST_CASE("truncated or malformed character files give clear errors", "[anim]") {
  test::TempDir dir;
  Scene scene;
  const auto truncated = [&](const std::string& src, size_t n, const std::string& name) {
    std::vector<char> b = bytes_of(src);
    b.resize(n);
    const std::string path = dir.file(name);
    std::ofstream(path, std::ios::binary).write(b.data(), static_cast<long>(b.size()));
    return path;
  };
  for (size_t n : {5, 14, 1000, 200000, 382000}) {
    const std::string path = truncated(kDwarf, n, "dwarf" + std::to_string(n) + ".ms3d");
    INFO(n << " bytes");
    const std::string e = test::input_error([&] { load_character(path, scene); });
    REQUIRE_THAT(e, Catch::StartsWith(path + ": "));
  }
  REQUIRE_THAT(test::input_error([&] { load_character(truncated(kDwarf, 5, "a.ms3d"), scene); }),
               Catch::Contains("MS3D000000"));
  for (size_t n : {8, 100, 2000, 100000}) {
    const std::string path = truncated(kFox, n, "fox" + std::to_string(n) + ".glb");
    INFO(n << " bytes");
    REQUIRE_THAT(test::input_error([&] { load_character(path, scene); }),
                 Catch::StartsWith(path + ": ") && Catch::Contains("GLB"));
  }
  // A model without a skeleton is not a character.
  const std::string still = kData + "/teapot/teapot.obj";
  REQUIRE_THAT(test::input_error([&] { load_character(still, scene); }),
               Catch::Contains("neither animation nor skinned mesh"));
}

}  // namespace zrak

namespace zrak {
namespace {

// A two-bone arm written as glTF (a .gltf and its .bin): joint "root" at the origin, joint
// "child" 1 up, bent about z by the clip "bend" from 0° (t = 0) to 90° (t = 1). Vertices:
// v0 (0,0,0), v1 (1,0,0) on root; v2 (0,2,0), v3 (1,2,0) on child; v4 (1,1.5,0) half on each,
// its normal (1,0,0), the others' (0,0,1).
std::string write_two_bone_gltf(const test::TempDir& dir) {
  std::vector<char> bin;
  const auto put = [&](std::initializer_list<float> v) {
    for (float f : v) bin.insert(bin.end(), reinterpret_cast<const char*>(&f), reinterpret_cast<const char*>(&f) + 4);
  };
  const auto put16 = [&](std::initializer_list<uint16_t> v) {
    for (uint16_t u : v) bin.insert(bin.end(), reinterpret_cast<const char*>(&u), reinterpret_cast<const char*>(&u) + 2);
  };
  put({0, 0, 0, 1, 0, 0, 0, 2, 0, 1, 2, 0, 1, 1.5f, 0});                  // 0: positions, 60 bytes
  put({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 1, 0, 0});                     // 60: normals
  put16({0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0});    // 120: joints, 40 bytes
  put({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0.5f, 0.5f, 0, 0});  // 160: weights, 80 bytes
  put16({0, 1, 4, 0, 4, 2, 4, 3, 2, 0});                                  // 240: indices (18 + 2 pad)
  put({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,                     // 260: inverse binds
       1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1});
  const float s = std::sqrt(0.5f);
  put({0, 1});                                                             // 388: key times
  put({0, 0, 0, 1, 0, 0, s, s});                                           // 396: rotations
  REQUIRE(bin.size() == 428);
  std::ofstream(dir.file("arm.bin"), std::ios::binary).write(bin.data(), static_cast<long>(bin.size()));
  const std::string gltf = R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0, 1]}],
    "nodes": [{"name": "skinned", "mesh": 0, "skin": 0}, {"name": "root", "children": [2]},
              {"name": "child", "translation": [0, 1, 0]}],
    "meshes": [{"name": "arm", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "JOINTS_0": 2,
                "WEIGHTS_0": 3}, "indices": 4}]}],
    "skins": [{"joints": [1, 2], "inverseBindMatrices": 5}],
    "animations": [{"name": "bend", "channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}],
                    "samplers": [{"input": 6, "output": 7, "interpolation": "LINEAR"}]}],
    "buffers": [{"uri": "arm.bin", "byteLength": 428}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 60}, {"buffer": 0, "byteOffset": 60, "byteLength": 60},
                    {"buffer": 0, "byteOffset": 120, "byteLength": 40}, {"buffer": 0, "byteOffset": 160, "byteLength": 80},
                    {"buffer": 0, "byteOffset": 240, "byteLength": 18}, {"buffer": 0, "byteOffset": 260, "byteLength": 128},
                    {"buffer": 0, "byteOffset": 388, "byteLength": 8}, {"buffer": 0, "byteOffset": 396, "byteLength": 32}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 5, "type": "VEC3", "min": [0, 0, 0], "max": [1, 2, 0]},
      {"bufferView": 1, "componentType": 5126, "count": 5, "type": "VEC3"},
      {"bufferView": 2, "componentType": 5123, "count": 5, "type": "VEC4"},
      {"bufferView": 3, "componentType": 5126, "count": 5, "type": "VEC4"},
      {"bufferView": 4, "componentType": 5123, "count": 9, "type": "SCALAR"},
      {"bufferView": 5, "componentType": 5126, "count": 2, "type": "MAT4"},
      {"bufferView": 6, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
      {"bufferView": 7, "componentType": 5126, "count": 2, "type": "VEC4"}]
  })";
  const std::string path = dir.file("arm.gltf");
  std::ofstream(path) << gltf;
  return path;
}

// The skin vertex whose bind position is `bind`.
size_t vertex_at(const SkinnedMesh& skin, const Vec3& bind) {
  for (size_t v = 0; v < skin.bind.positions.size(); ++v)
    if (glm::length(skin.bind.positions[v] - bind) < 1e-6f) return v;
  FAIL("no skin vertex at (" << bind.x << ", " << bind.y << ", " << bind.z << ")");
  return 0;
}

void check_near(const Vec3& got, const Vec3& want, float eps = 1e-5f) {
  INFO("got (" << got.x << ", " << got.y << ", " << got.z << "), want (" << want.x << ", " << want.y << ", " << want.z
               << ")");
  CHECK(glm::length(got - want) <= eps);
}

// Every rigid part's triangles at `pose` (world_from_node), as world-space corner triples.
std::vector<std::array<Vec3, 3>> rigid_triangles(const CharacterParts& parts, const std::vector<glm::mat4>& pose) {
  std::vector<std::array<Vec3, 3>> out;
  for (size_t p = 0; p < parts.parts.size(); ++p)
    for (const MeshObject& o : parts.parts[p].meshes)
      for (size_t t = 0; t < o.mesh.triangle_count(); ++t) {
        std::array<Vec3, 3> tri;
        for (int k = 0; k < 3; ++k)
          tri[k] = Vec3(pose[static_cast<size_t>(parts.part_node[p])] * glm::vec4(o.mesh.vertex(t, k), 1.0f));
        out.push_back(tri);
      }
  return out;
}

// The skins' triangles at `pose`.
std::vector<std::array<Vec3, 3>> skinned_triangles(const CharacterParts& parts, const std::vector<glm::mat4>& pose) {
  std::vector<std::array<Vec3, 3>> out;
  for (const SkinnedMesh& skin : parts.skins) {
    Mesh m = skin.bind;
    skin.skin(pose, m);
    for (size_t t = 0; t < m.triangle_count(); ++t) out.push_back({m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2)});
  }
  return out;
}

// The largest distance from a triangle of `a` to its match in `b` (same corners in order),
// matching each of b's triangles at most once; fails when one has no match within `eps`.
float match_triangles(const std::vector<std::array<Vec3, 3>>& a, const std::vector<std::array<Vec3, 3>>& b,
                      float eps) {
  REQUIRE(a.size() <= b.size());
  // Buckets of b by its first corner on a grid of cell 4·eps (neighbours searched too).
  const float cell = 4.0f * eps;
  std::map<std::array<long, 3>, std::vector<size_t>> grid;
  auto key = [&](const Vec3& p) {
    return std::array<long, 3>{std::lround(std::floor(p.x / cell)), std::lround(std::floor(p.y / cell)),
                               std::lround(std::floor(p.z / cell))};
  };
  for (size_t i = 0; i < b.size(); ++i) grid[key(b[i][0])].push_back(i);
  std::vector<bool> used(b.size(), false);
  float worst = 0.0f;
  for (size_t i = 0; i < a.size(); ++i) {
    const std::array<long, 3> k = key(a[i][0]);
    float best = INFINITY;
    size_t best_j = 0;
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == grid.end()) continue;
          for (size_t j : it->second) {
            if (used[j]) continue;
            float d = 0.0f;
            for (int c = 0; c < 3; ++c) d = std::max(d, glm::length(a[i][c] - b[j][c]));
            if (d < best) best = d, best_j = j;
          }
        }
    INFO("triangle " << i);
    REQUIRE(best <= eps);
    used[best_j] = true;
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

TEST_CASE("smooth skinning: a two-bone bend gives the hand-computed vertices and normals", "[anim]") {
  test::TempDir dir;
  const std::string path = write_two_bone_gltf(dir);
  Scene scene;
  CharacterParts parts;
  const Character arm = load_character(path, scene, &parts, Skinning::kSmooth);
  REQUIRE(parts.skins.size() == 1);
  CHECK(parts.parts.empty());  // the only mesh is skinned: no rigid parts
  const SkinnedMesh& skin = parts.skins[0];
  REQUIRE(skin.bind.positions.size() == 5);
  REQUIRE(skin.triangle_material.size() == 3);
  // Halfway through the clip the child is bent 45°: M_child = T(0,1,0) · Rz(45°) · T(0,−1,0).
  Mesh posed;
  skin.skin(arm.pose(0.5), posed);
  const float c = std::sqrt(0.5f);
  check_near(posed.positions[vertex_at(skin, {0, 0, 0})], {0, 0, 0});
  check_near(posed.positions[vertex_at(skin, {1, 0, 0})], {1, 0, 0});
  check_near(posed.positions[vertex_at(skin, {0, 2, 0})], {-c, 1 + c, 0});
  check_near(posed.positions[vertex_at(skin, {1, 2, 0})], {0, 1 + 2 * c, 0});
  // v4 = ½ (1, 1.5, 0) + ½ M_child (1, 1.5, 0) = ½ (1, 1.5, 0) + ½ (c − c/2, 1 + c + c/2, 0).
  check_near(posed.positions[vertex_at(skin, {1, 1.5f, 0})], {0.5f + 0.25f * c, 0.75f + 0.5f + 0.75f * c, 0});
  // Its normal: normalize(½ (1,0,0) + ½ (c, c, 0)) = (cos 22.5°, sin 22.5°, 0).
  check_near(posed.normals[vertex_at(skin, {1, 1.5f, 0})], {std::cos(0.3926991f), std::sin(0.3926991f), 0});
  check_near(posed.normals[vertex_at(skin, {0, 2, 0})], {0, 0, 1});
  // At the bind pose (t = 0) nothing moves.
  skin.skin(arm.pose(0.0), posed);
  for (size_t v = 0; v < 5; ++v) check_near(posed.positions[v], skin.bind.positions[v]);
}

TEST_CASE("smooth skinning: at the bind pose the skin is the rigid split, and MS3D's one-bone skin at any pose",
          "[anim]") {
  for (const std::string& path : {kRobot, kDwarf}) {
    CAPTURE(path);
    Scene rigid_scene, smooth_scene;
    CharacterParts rigid, smooth;
    const Character c = load_character(path, rigid_scene, &rigid, Skinning::kRigid);
    load_character(path, smooth_scene, &smooth, Skinning::kSmooth);
    REQUIRE(!smooth.skins.empty());
    // The bind pose: every bone where its inverse bind matrix puts it (M_i = identity), the
    // other nodes at rest. The unskinned meshes stay rigid parts; the skinned ones are all in the skins.
    std::vector<glm::mat4> rest = c.skeleton.world(c.skeleton.rest_pose());
    for (const SkinnedMesh& skin : smooth.skins)
      for (size_t b = 0; b < skin.bone_node.size(); ++b)
        rest[static_cast<size_t>(skin.bone_node[b])] = glm::inverse(skin.bone_offset[b]);
    std::vector<std::array<Vec3, 3>> smooth_tris = skinned_triangles(smooth, rest);
    const std::vector<std::array<Vec3, 3>> smooth_rigid_parts = rigid_triangles(smooth, rest);
    smooth_tris.insert(smooth_tris.end(), smooth_rigid_parts.begin(), smooth_rigid_parts.end());
    Bounds3 b;
    for (const auto& t : smooth_tris) b.extend(t[0]);
    const float eps = 1e-5f * glm::length(b.extent());  // float rounding: M·(offset·p) vs (M·offset)·p
    const std::vector<std::array<Vec3, 3>> rigid_tris = rigid_triangles(rigid, rest);
    REQUIRE(rigid_tris.size() == smooth_tris.size());
    CHECK(match_triangles(rigid_tris, smooth_tris, eps) <= eps);
    if (path == kDwarf) {
      // MS3D: one bone per vertex. At any pose a triangle whose three vertices hang on one
      // bone is where the rigid split puts it; one that spans two bones the rigid split
      // carries whole by one of them (the crack at the joint), smooth skinning stretches.
      const std::vector<glm::mat4> pose = c.pose(1.3);
      std::vector<std::array<Vec3, 3>> one_bone;
      size_t spanning = 0;
      for (const SkinnedMesh& skin : smooth.skins) {
        Mesh m = skin.bind;
        skin.skin(pose, m);
        for (size_t t = 0; t < m.triangle_count(); ++t) {
          uint32_t bones[3];
          for (int k = 0; k < 3; ++k) {
            const uint32_t v = m.triangles[t][k];
            REQUIRE(skin.first_influence[v + 1] - skin.first_influence[v] == 1);
            bones[k] = skin.influences[skin.first_influence[v]].first;
          }
          if (bones[0] == bones[1] && bones[1] == bones[2])
            one_bone.push_back({m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2)});
          else
            ++spanning;
        }
      }
      CHECK(spanning > 0);
      INFO(one_bone.size() << " one-bone triangles, " << spanning << " spanning two or three bones");
      CHECK(match_triangles(one_bone, rigid_triangles(rigid, pose), eps) <= eps);
    }
  }
}

}  // namespace zrak
