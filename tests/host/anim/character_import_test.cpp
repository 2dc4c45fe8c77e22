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
