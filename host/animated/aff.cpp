#include "host/animated/aff.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <unordered_map>
#include <utility>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/log.h"
#include "host/scene/texture.h"
#include "host/core/timing.h"
#include "host/core/image_size.h"

namespace zrak {
namespace {

namespace fs = std::filesystem;

constexpr int kConeSegments = 32;        // a `c` cone or cylinder becomes 2 × 32 triangles
constexpr int kMaxIncludeDepth = 64;     // deeper means a file includes itself
constexpr long kMaxCount = 1L << 21;     // vertices/keys/… in one command (BART: ≤ 5,025)

// --- Tokens --------------------------------------------------------------------------------

// Whitespace-separated tokens of one file with their line numbers. `%` or `#` at the start
// of a token comments out the rest of the line (BART allows comments where a command may
// start; accepting them anywhere between tokens is a superset). CR is whitespace.
class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path), text_(read_file(path)) {}

  const std::string& path() const { return path_; }
  long line() const { return line_; }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_, line_, what); }

  // The next token, or false at the end of the file.
  bool next(std::string& token) {
    skip_space();
    line_ = cursor_line_;
    if (pos_ >= text_.size()) return false;
    const size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    token.assign(text_.data() + start, pos_ - start);
    return true;
  }

  std::string token(const std::string& expected) {
    std::string t;
    if (!next(t)) fail("unexpected end of file: expected " + expected);
    return t;
  }

  void expect(const std::string& word) {
    const std::string t = token("'" + word + "'");
    if (t != word) fail("expected '" + word + "', got " + quote_excerpt(t));
  }

  double number(const std::string& what) {
    const std::string t = token(what);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0') fail("expected " + what + " (a number), got " + quote_excerpt(t));
    if (!std::isfinite(v)) fail(what + " is not a finite number: " + quote_excerpt(t));
    return v;
  }

  long count(const std::string& what, long min, long max = kMaxCount) {
    const std::string t = token(what);
    char* end = nullptr;
    const long v = std::strtol(t.c_str(), &end, 10);
    if (end == t.c_str() || *end != '\0' || v < min || v > max)
      fail("expected " + what + " (a whole number " + std::to_string(min) + " … " +
           std::to_string(max) + "), got " + quote_excerpt(t));
    return v;
  }

  DVec3 vec3(const std::string& what) {
    const double x = number(what + " x"), y = number(what + " y");
    return DVec3(x, y, number(what + " z"));
  }

  // Whether the next token is a number (the optional colour of `l`); consumes nothing.
  bool next_is_number() {
    const size_t pos = pos_;
    const long line = line_, cursor = cursor_line_;
    std::string t;
    bool numeric = false;
    if (next(t)) {
      char* end = nullptr;
      std::strtod(t.c_str(), &end);
      numeric = end != t.c_str() && *end == '\0';
    }
    pos_ = pos, line_ = line, cursor_line_ = cursor;
    return numeric;
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

  void skip_space() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '%' || c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (is_space(c)) {
        if (c == '\n') ++cursor_line_;
        ++pos_;
      } else {
        return;
      }
    }
  }

  std::string path_;
  std::vector<char> text_;
  size_t pos_ = 0;
  long line_ = 1, cursor_line_ = 1;  // line of the last token; line of the cursor
};

// BART's reference stores every real as a 32-bit float; key data rounded the same way
// reproduces its curves to ~1e-8 (docs/bart-format.md, "Checks").
double as_float(double v) { return double(float(v)); }

// --- Transforms ----------------------------------------------------------------------------

glm::dmat4 rotation(const DVec3& axis, double angle_radians) {
  if (angle_radians == 0.0) return glm::dmat4(1.0);
  return glm::rotate(glm::dmat4(1.0), angle_radians, axis);
}

// T · R · S, as `xs` and animated transforms compose (docs/bart-format.md, "Transforms",
// "Animation").
glm::dmat4 trs(const DVec3& t, const glm::dmat3& r, const DVec3& s) {
  glm::dmat4 m(r);
  m[0] *= s.x, m[1] *= s.y, m[2] *= s.z;
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

// --- Materials -----------------------------------------------------------------------------

// NFF/AFF material → zrak's (docs/architecture.md, "Shading model": one colour, scalar
// coefficients, no material ambient):
//   colour C = diffuse RGB (`fm`) or r g b (`f`), times the mesh's texture when it has one;
//     an `fm` with zero diffuse but some ambient (the kitchen's garden) takes the ambient RGB;
//   kd = 1 for `fm` (the diffuse RGB already carries it), Kd for `f`;
//   ks = the specular RGB's mean (`fm`) or Ks (`f`); shininess = Shine as written — zrak's
//     specular is R·V Phong, which NFF's exponent is meant for (the reference's 4×Shine hint is
//     for a Blinn N·H implementation);
//   kr = ks: NFF has no mirror coefficient and Whitted-style NFF renderers (Haines' SPD, the
//     BART reference's hint) weight the reflected ray by Ks;
//   kt = T; ior = the file's ior, or 1 where T = 0 or ior ≤ 0 (3 Robots materials: "ior 0").
// The material ambient RGB has no place of its own: scene.settings.ambient = `am` × the median
// over the scene's materials of mean(ambient) / mean(diffuse), so an average material gets
// the ambient the file intends (kitchen: 2.5 × 0.2 = 0.5).
struct AffMaterial {
  std::vector<double> numbers;  // the command's numbers (the cache key); empty: none set yet
  Material material;
  double ambient_ratio = -1.0;  // mean(ambient) / mean(diffuse); < 0: not an `fm` with diffuse
};

double mean(const DVec3& v) { return (v.x + v.y + v.z) / 3.0; }

float refraction_index(double t, double ior) { return float(t > 0.0 && ior > 0.0 ? ior : 1.0); }

AffMaterial material_from_fm(const std::vector<double>& n) {
  const DVec3 ambient(n[0], n[1], n[2]), diffuse(n[3], n[4], n[5]), specular(n[6], n[7], n[8]);
  AffMaterial m;
  m.numbers = n;
  const bool ambient_only = mean(diffuse) == 0.0 && mean(ambient) > 0.0;
  m.material.color = MaterialParam::rgb(Vec3(ambient_only ? ambient : diffuse));
  m.material.kd = MaterialParam::value(1.0f);
  m.material.ks = MaterialParam::value(float(mean(specular)));
  m.material.kr = m.material.ks;
  m.material.shininess = MaterialParam::value(float(n[9]));
  m.material.kt = MaterialParam::value(float(n[10]));
  m.material.ior = MaterialParam::value(refraction_index(n[10], n[11]));
  if (mean(diffuse) > 0.0) m.ambient_ratio = mean(ambient) / mean(diffuse);
  return m;
}

AffMaterial material_from_f(const std::vector<double>& n) {
  AffMaterial m;
  m.numbers = n;
  m.numbers.insert(m.numbers.begin(), -1.0);  // keeps `f` and `fm` keys apart
  m.material.color = MaterialParam::rgb(Vec3(n[0], n[1], n[2]));
  m.material.kd = MaterialParam::value(float(n[3]));
  m.material.ks = MaterialParam::value(float(n[4]));
  m.material.kr = m.material.ks;
  m.material.shininess = MaterialParam::value(float(n[5]));
  m.material.kt = MaterialParam::value(float(n[6]));
  m.material.ior = MaterialParam::value(refraction_index(n[6], n[7]));
  return m;
}

// --- The parser ----------------------------------------------------------------------------

// One open `x` or `xs` block: the space geometry goes to (a transform's sub-scene, or the
// world) and the static chain from that space to the block's inside.
struct Block {
  int transform = -1;                 // innermost enclosing `x`; -1: the world
  glm::dmat4 space_from_local{1.0};
  std::string path;                   // where the block opened (errors about unclosed blocks)
  long line = 0;
};

// A `k` block's definition site, for the warning about unused ones.
struct AnimationSite {
  std::string path;
  long line = 0;
};

class Parser {
 public:
  Parser(AffScene& out, const std::string& root) : out_(out), root_dir_(fs::path(root).parent_path()) {
    blocks_.push_back(Block{});
  }

  void parse_file(const std::string& path, int depth);
  void finish(const std::string& root);

 private:
  void command(Reader& r, const std::string& cmd, int depth);
  void view(Reader& r);
  void light(Reader& r, bool named);
  void animation_range(Reader& r);
  void material(Reader& r, bool aff);
  void include(Reader& r, int depth);
  void static_transform(Reader& r);
  void animated_transform(Reader& r);
  void close_block(Reader& r);
  void keyframes(Reader& r);
  void mesh(Reader& r);
  void polygon(Reader& r, bool normals);
  void textured_triangle(Reader& r, bool normals);
  void cone(Reader& r);
  void sphere(Reader& r);
  void animated_triangle(Reader& r);

  std::string find_file(const Reader& r, const std::string& name, bool texture) const;
  int texture(const Reader& r, const std::string& name);
  uint32_t material_index(int texture);
  SubScene* current_sub_scene();
  MeshObject& new_object(const Reader& r);
  void finish_object(MeshObject& object, bool flip);
  Vec3 to_space(const DVec3& p) const;
  Vec3 normal_to_space(const DVec3& n) const;
  void open_block(const Reader& r, int transform, const glm::dmat4& space_from_local);

  AffScene& out_;
  fs::path root_dir_;
  std::vector<Block> blocks_;
  AffMaterial current_;
  std::map<std::pair<std::vector<double>, int>, uint32_t> material_cache_;
  std::vector<double> ambient_ratios_;
  std::unordered_map<std::string, int> texture_cache_;
  std::map<std::string, int> animation_by_name_;
  std::vector<AnimationSite> animation_sites_;
  std::vector<std::pair<std::string, int>> named_lights_;  // `la` name, index into lights
  std::map<int, size_t> tpa_by_transform_;  // innermost `x` (-1: the world) -> animated_triangles
  int detail_level_ = 0;
};

void Parser::parse_file(const std::string& path, int depth) {
  Reader r(path);
  std::string cmd;
  while (r.next(cmd)) command(r, cmd, depth);
}

void Parser::command(Reader& r, const std::string& cmd, int depth) {
  if (cmd == "v") return view(r);
  if (cmd == "b") return void(out_.scene.settings.background = Vec3(r.vec3("background colour")));
  if (cmd == "am") return void(out_.ambient_light = Vec3(r.vec3("ambient light")));
  if (cmd == "l" || cmd == "la") return light(r, cmd == "la");
  if (cmd == "a") return animation_range(r);
  if (cmd == "f" || cmd == "fm") return material(r, cmd == "fm");
  if (cmd == "i") return include(r, depth);
  if (cmd == "d") return void(detail_level_ = int(r.count("detail level", 0, 1 << 30)));
  if (cmd == "xs") return static_transform(r);
  if (cmd == "x") return animated_transform(r);
  if (cmd == "}") return close_block(r);
  if (cmd == "k") return keyframes(r);
  if (cmd == "m") return mesh(r);
  if (cmd == "p" || cmd == "pp") return polygon(r, cmd == "pp");
  if (cmd == "tt" || cmd == "ttp") return textured_triangle(r, cmd == "ttp");
  if (cmd == "c") return cone(r);
  if (cmd == "s") return sphere(r);
  if (cmd == "tpa") return animated_triangle(r);
  if (cmd == "{") r.fail("'{' without an 'x' or 'xs' before it");
  r.fail("unknown command " + quote_excerpt(cmd));
}

// `v` from at up angle hither resolution, in this order.
void Parser::view(Reader& r) {
  r.expect("from");
  const DVec3 from = r.vec3("from");
  r.expect("at");
  const DVec3 at = r.vec3("at");
  r.expect("up");
  const DVec3 up = r.vec3("up");
  r.expect("angle");
  const double angle = r.number("angle");
  if (!(angle > 0.0 && angle < 180.0)) r.fail("angle must lie between 0 and 180 degrees");
  r.expect("hither");
  const double hither = r.number("hither");
  r.expect("resolution");
  const int width = int(r.count("resolution width", 1, kMaxImageSide));
  const int height = int(r.count("resolution height", 1, kMaxImageSide));

  const DVec3 forward = at - from;
  if (glm::length(forward) == 0.0) r.fail("'at' equals 'from'");
  const DVec3 right = glm::cross(forward, up);
  if (glm::length(right) <= 1e-9 * glm::length(forward) * glm::length(up))
    r.fail("'up' is zero or parallel to the view direction");
  Camera& c = out_.view_camera;
  c.position = Vec3(from);
  c.forward = Vec3(glm::normalize(forward));
  c.up = Vec3(glm::normalize(glm::cross(right, forward)));
  c.fov_y_degrees = float(angle);
  out_.hither = float(hither < 0.0001 ? 1.0 : hither);  // the reference's rule
  out_.scene.settings.width = width;
  out_.scene.settings.height = height;
}

// `l x y z [r g b]`, `la name x y z [r g b]`: a point light, white by default.
void Parser::light(Reader& r, bool named) {
  Light light;
  if (named) light.name = r.token("a light name");
  light.position = Vec3(r.vec3("light position"));
  if (r.next_is_number()) light.color = Vec3(r.vec3("light colour"));
  if (named) named_lights_.emplace_back(light.name, int(out_.scene.lights.size()));
  out_.scene.lights.push_back(light);
}

void Parser::animation_range(Reader& r) {
  out_.start_time = r.number("start time");
  out_.end_time = r.number("end time");
  out_.frame_count = int(r.count("frame count", 1, 1 << 30));
  if (out_.end_time < out_.start_time) r.fail("the end time lies before the start time");
}

void Parser::material(Reader& r, bool aff) {
  std::vector<double> n(aff ? 12 : 8);
  for (size_t i = 0; i < n.size(); ++i) {
    n[i] = r.number("material parameter " + std::to_string(i + 1) + " of " + std::to_string(n.size()));
    if (n[i] < 0.0) r.fail("material parameter " + std::to_string(i + 1) + " is negative");
  }
  current_ = aff ? material_from_fm(n) : material_from_f(n);
}

// `i detail name`: the file is parsed here, in the current state, when detail ≤ the `d` level.
void Parser::include(Reader& r, int depth) {
  const long detail = r.count("include detail level", 0, 1L << 30);
  const std::string name = r.token("an include file name");
  if (detail > detail_level_) return;
  if (depth >= kMaxIncludeDepth)
    r.fail("includes nest deeper than " + std::to_string(kMaxIncludeDepth) + " (a file including itself?)");
  parse_file(find_file(r, name, false), depth + 1);
}

std::string Parser::find_file(const Reader& r, const std::string& name, bool texture) const {
  const fs::path here = fs::path(r.path()).parent_path();
  std::vector<fs::path> candidates = {here / name, root_dir_ / name};
  if (texture) {
    candidates.push_back(here / ".." / "TextureFiles" / name);
    candidates.push_back(root_dir_ / ".." / "TextureFiles" / name);
  }
  for (const fs::path& p : candidates)
    if (fs::is_regular_file(p)) return p.lexically_normal().string();
  r.fail(std::string(texture ? "texture" : "include") + " '" + name + "' not found (looked in " +
         here.string() + (texture ? " and ../TextureFiles" : "") + ")");
}

void Parser::open_block(const Reader& r, int transform, const glm::dmat4& space_from_local) {
  blocks_.push_back(Block{transform, space_from_local, r.path(), r.line()});
}

// `xs sx sy sz ax ay az angle tx ty tz { … }`
void Parser::static_transform(Reader& r) {
  const DVec3 s = r.vec3("scale");
  const DVec3 axis = r.vec3("rotation axis");
  const double angle = glm::radians(r.number("rotation angle"));
  const DVec3 t = r.vec3("translation");
  if (angle != 0.0 && glm::length(axis) == 0.0) r.fail("rotation about a zero axis");
  r.expect("{");
  const glm::dmat3 rot(rotation(axis, angle));
  open_block(r, blocks_.back().transform, blocks_.back().space_from_local * trs(t, rot, s));
}

// `x name { … }`: a new transform node below the innermost one.
void Parser::animated_transform(Reader& r) {
  AffTransform node;
  node.name = r.token("a transform name");
  node.parent = blocks_.back().transform;
  node.parent_from_block = blocks_.back().space_from_local;
  r.expect("{");
  out_.transforms.push_back(node);
  open_block(r, int(out_.transforms.size() - 1), glm::dmat4(1.0));
}

void Parser::close_block(Reader& r) {
  if (blocks_.size() == 1) r.fail("'}' without an open 'x' or 'xs' block");
  blocks_.pop_back();
}

// The rows of one `transl`, `rot` or `scale` section.
std::vector<KbKey> vector_keys(Reader& r, const std::string& section) {
  const long n = r.count(section + " key count", 4);
  std::vector<KbKey> keys(static_cast<size_t>(n));
  for (KbKey& k : keys) {
    k.time = as_float(r.number(section + " key time"));
    const DVec3 v = r.vec3(section + " key value");
    k.value = DVec3(as_float(v.x), as_float(v.y), as_float(v.z));
    k.tension = as_float(r.number("tension"));
    k.continuity = as_float(r.number("continuity"));
    k.bias = as_float(r.number("bias"));
  }
  return keys;
}

std::vector<KbRotationKey> rotation_keys(Reader& r) {
  const long n = r.count("rot key count", 4);
  std::vector<KbRotationKey> keys(static_cast<size_t>(n));
  for (KbRotationKey& k : keys) {
    k.time = as_float(r.number("rot key time"));
    const DVec3 a = r.vec3("rotation axis");
    k.axis = DVec3(as_float(a.x), as_float(a.y), as_float(a.z));
    k.angle_radians = glm::radians(as_float(r.number("rotation angle")));
    k.tension = as_float(r.number("tension"));
    k.continuity = as_float(r.number("continuity"));
    k.bias = as_float(r.number("bias"));
  }
  return keys;
}

// `k name { transl N … rot N … scale N … }`; a later block of the same name replaces it.
void Parser::keyframes(Reader& r) {
  AffAnimation a;
  a.name = r.token("an animation name");
  const AnimationSite site{r.path(), r.line()};
  r.expect("{");
  for (std::string section = r.token("a section or '}'"); section != "}";
       section = r.token("a section or '}'")) {
    const bool repeated = (section == "transl" && !a.translation.empty()) ||
                          (section == "rot" && !a.rotation.empty()) ||
                          (section == "scale" && !a.scale.empty());
    if (repeated) r.fail("section '" + section + "' given twice in 'k " + a.name + "'");
    if (section == "transl") a.translation.emplace_back(vector_keys(r, "transl"));
    else if (section == "scale") a.scale.emplace_back(vector_keys(r, "scale"));
    else if (section == "rot") a.rotation.emplace_back(rotation_keys(r));
    else if (section == "visibility") r.fail("visibility keys are not supported");
    else r.fail("unknown section " + quote_excerpt(section) + " in 'k " + a.name + "' (transl, rot, scale)");
  }
  const auto [it, added] = animation_by_name_.emplace(a.name, int(out_.animations.size()));
  if (added) {
    out_.animations.push_back(std::move(a));
    animation_sites_.push_back(site);
  } else {
    out_.animations[size_t(it->second)] = std::move(a);
    animation_sites_[size_t(it->second)] = site;
  }
}

int Parser::texture(const Reader& r, const std::string& name) {
  const std::string path = find_file(r, name, true);
  const auto found = texture_cache_.find(path);
  if (found != texture_cache_.end()) return found->second;
  try {
    const int index = add_texture(out_.scene, path, 3, TextureWrap::kRepeat);
    texture_cache_.emplace(path, index);
    return index;
  } catch (const InputError& e) {
    r.fail("texture '" + name + "': " + e.what());
  }
}

uint32_t Parser::material_index(int texture) {
  if (current_.numbers.empty() && texture < 0) return 0;  // no material set yet: the default
  const auto key = std::make_pair(current_.numbers, texture);
  const auto found = material_cache_.find(key);
  if (found != material_cache_.end()) return found->second;

  Material m = current_.material;
  m.name = "aff" + std::to_string(material_cache_.size());
  if (texture >= 0) {
    m.color.texture = texture;
    m.name += " " + fs::path(out_.scene.textures[size_t(texture)].path).filename().string();
  }
  if (current_.ambient_ratio >= 0.0) ambient_ratios_.push_back(current_.ambient_ratio);
  const uint32_t index = uint32_t(out_.scene.materials.size());
  out_.scene.materials.push_back(m);
  material_cache_.emplace(key, index);
  return index;
}

// The sub-scene of the innermost `x` block, created with its instance on first use; nullptr
// outside every `x` (the world).
SubScene* Parser::current_sub_scene() {
  const int t = blocks_.back().transform;
  if (t < 0) return nullptr;
  AffTransform& node = out_.transforms[size_t(t)];
  if (node.instance < 0) {
    node.instance = int(out_.scene.instances.size());
    Instance instance;
    instance.name = node.name;
    instance.sub_scene = uint32_t(out_.scene.sub_scenes.size());
    out_.scene.instances.push_back(instance);
    out_.scene.sub_scenes.push_back(SubScene{node.name, {}, {}});
  }
  return &out_.scene.sub_scenes[out_.scene.instances[size_t(node.instance)].sub_scene];
}

// A mesh object for one geometry command, named after its file and line.
MeshObject& Parser::new_object(const Reader& r) {
  SubScene* sub = current_sub_scene();
  std::vector<MeshObject>& objects = sub ? sub->meshes : out_.scene.meshes;
  objects.emplace_back();
  MeshObject& o = objects.back();
  o.name = fs::path(r.path()).filename().string() + ":" + std::to_string(r.line());
  o.group = sub ? sub->name : "";
  o.mesh.source = r.path() + ":" + std::to_string(r.line());  // validate_mesh's errors name it
  return o;
}

Vec3 Parser::to_space(const DVec3& p) const {
  return Vec3(blocks_.back().space_from_local * glm::dvec4(p, 1.0));
}

Vec3 Parser::normal_to_space(const DVec3& n) const {
  const DVec3 m = glm::transpose(glm::inverse(glm::dmat3(blocks_.back().space_from_local))) * n;
  const double len = glm::length(m);
  return len > 0.0 ? Vec3(m / len) : Vec3(0.0f);
}

// Keeps triangles facing the same way under a mirroring transform (turns them over when
// `flip`), then checks the mesh and counts its degenerate triangles.
void Parser::finish_object(MeshObject& object, bool flip) {
  if ((glm::determinant(glm::dmat3(blocks_.back().space_from_local)) < 0.0) != flip)
    for (glm::uvec3& tri : object.mesh.triangles) std::swap(tri.y, tri.z);
  validate_mesh(object.mesh);
}

// `m vertices N … [normals N …] [texturecoords N name …] triangles N …`; the three index
// lists are independent, so each distinct (vertex, normal, uv) corner becomes one vertex.
void Parser::mesh(Reader& r) {
  MeshObject& object = new_object(r);
  r.expect("vertices");
  std::vector<DVec3> positions(size_t(r.count("vertex count", 1)));
  for (DVec3& p : positions) p = r.vec3("vertex");
  std::vector<DVec3> normals;
  std::vector<Vec2> uvs;
  int tex = -1;
  std::string section = r.token("'normals', 'texturecoords' or 'triangles'");
  if (section == "normals") {
    normals.resize(size_t(r.count("normal count", 1)));
    for (DVec3& n : normals) n = r.vec3("normal");
    section = r.token("'texturecoords' or 'triangles'");
  }
  if (section == "texturecoords") {
    uvs.resize(size_t(r.count("texture coordinate count", 1)));
    tex = texture(r, r.token("a texture name"));
    for (Vec2& uv : uvs) {
      const double u = r.number("u"), v = r.number("v");
      uv = Vec2(float(u), float(1.0 - v));  // AFF's v = 0 is the image's top row; zrak's the bottom
    }
    section = r.token("'triangles'");
  }
  if (section != "triangles") r.fail("expected 'triangles' in a mesh, got " + quote_excerpt(section));

  const size_t tris = size_t(r.count("triangle count", 1));
  const size_t lists = 1 + (normals.empty() ? 0 : 1) + (uvs.empty() ? 0 : 1);
  const size_t sizes[3] = {positions.size(), normals.empty() ? uvs.size() : normals.size(), uvs.size()};
  std::unordered_map<uint64_t, uint32_t> corner_vertex;
  Mesh& mesh = object.mesh;
  for (size_t t = 0; t < tris; ++t) {
    long index[3][3] = {};
    for (size_t list = 0; list < lists; ++list)
      for (int k = 0; k < 3; ++k) index[list][k] = r.count("triangle index", 0, long(sizes[list]) - 1);
    glm::uvec3 tri;
    for (int k = 0; k < 3; ++k) {
      const long vi = index[0][k], ni = normals.empty() ? 0 : index[1][k],
                 ti = uvs.empty() ? 0 : index[lists - 1][k];
      const uint64_t key = (uint64_t(vi) << 42) | (uint64_t(ni) << 21) | uint64_t(ti);
      const auto [it, added] = corner_vertex.emplace(key, uint32_t(mesh.positions.size()));
      if (added) {
        mesh.positions.push_back(to_space(positions[size_t(vi)]));
        if (!normals.empty()) mesh.normals.push_back(normal_to_space(normals[size_t(ni)]));
        if (!uvs.empty()) mesh.uvs.push_back(uvs[size_t(ti)]);
      }
      tri[k] = it->second;
    }
    mesh.triangles.push_back(tri);
  }
  object.triangle_material.assign(tris, material_index(tex));
  finish_object(object, false);
}

// `p N` (N rows xyz) or `pp N` (N rows xyz + normal): a convex polygon, fan-triangulated.
void Parser::polygon(Reader& r, bool with_normals) {
  MeshObject& object = new_object(r);
  const long n = r.count("polygon vertex count", 3);
  for (long i = 0; i < n; ++i) {
    object.mesh.positions.push_back(to_space(r.vec3("polygon vertex")));
    if (with_normals) object.mesh.normals.push_back(normal_to_space(r.vec3("polygon normal")));
  }
  for (uint32_t i = 1; i + 1 < uint32_t(n); ++i) object.mesh.triangles.emplace_back(0, i, i + 1);
  object.triangle_material.assign(object.mesh.triangles.size(), material_index(-1));
  finish_object(object, false);
}

// `tt name` (3 rows x y z u v) or `ttp name` (3 rows x y z nx ny nz u v).
void Parser::textured_triangle(Reader& r, bool with_normals) {
  MeshObject& object = new_object(r);
  const int tex = texture(r, r.token("a texture name"));
  for (int k = 0; k < 3; ++k) {
    object.mesh.positions.push_back(to_space(r.vec3("triangle vertex")));
    if (with_normals) object.mesh.normals.push_back(normal_to_space(r.vec3("triangle normal")));
    const double u = r.number("u"), v = r.number("v");
    object.mesh.uvs.emplace_back(float(u), float(1.0 - v));  // v = 0: the image's top row
  }
  object.mesh.triangles.emplace_back(0, 1, 2);
  object.triangle_material.assign(1, material_index(tex));
  finish_object(object, false);
}

// `c base r_base apex r_apex`: an open truncated cone, kConeSegments quads around its axis.
// Negative radii (both): only the inside is visible, so the triangles face inwards.
void Parser::cone(Reader& r) {
  MeshObject& object = new_object(r);
  const DVec3 base = r.vec3("cone base");
  double r0 = r.number("cone base radius");
  const DVec3 apex = r.vec3("cone apex");
  double r1 = r.number("cone apex radius");
  const bool inside = r0 < 0.0;
  if (inside) r0 = -r0, r1 = -r1;
  const DVec3 axis = apex - base;
  const double height = glm::length(axis);
  if (height == 0.0) r.fail("the cone's base and apex coincide");
  if (r1 < 0.0 || (r0 == 0.0 && r1 == 0.0)) r.fail("the cone's radii must be both positive or both negative");

  // A frame (u, v, d) around the axis d; side normals tilt by the radius difference.
  const DVec3 d = axis / height;
  const DVec3 u = glm::normalize(glm::cross(std::abs(d.x) < 0.9 ? DVec3(1, 0, 0) : DVec3(0, 1, 0), d));
  const DVec3 v = glm::cross(d, u);
  for (int i = 0; i < kConeSegments; ++i) {
    const double phi = glm::two_pi<double>() * i / kConeSegments;
    const DVec3 radial = std::cos(phi) * u + std::sin(phi) * v;
    const DVec3 normal = (inside ? -1.0 : 1.0) * glm::normalize(height * radial + (r0 - r1) * d);
    object.mesh.positions.push_back(to_space(base + r0 * radial));
    object.mesh.positions.push_back(to_space(apex + r1 * radial));
    object.mesh.normals.push_back(normal_to_space(normal));
    object.mesh.normals.push_back(normal_to_space(normal));
    const uint32_t b0 = 2 * uint32_t(i), a0 = b0 + 1;
    const uint32_t b1 = 2 * uint32_t((i + 1) % kConeSegments), a1 = b1 + 1;
    object.mesh.triangles.emplace_back(b0, b1, a1);
    object.mesh.triangles.emplace_back(b0, a1, a0);
  }
  object.triangle_material.assign(object.mesh.triangles.size(), material_index(-1));
  finish_object(object, inside);
}

// `s centre radius`; a negative radius (inside visible) is its absolute value, as zrak's
// spheres are seen from both sides. Only similarity transforms keep a sphere a sphere.
void Parser::sphere(Reader& r) {
  const DVec3 centre = r.vec3("sphere centre");
  const double radius = std::abs(r.number("sphere radius"));
  if (radius == 0.0) r.fail("the sphere's radius is zero");
  const glm::dmat3 m(blocks_.back().space_from_local);
  const double scale = glm::length(m[0]);
  const glm::dmat3 mtm = glm::transpose(m) * m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::abs(mtm[i][j] - (i == j ? scale * scale : 0.0)) > 1e-6 * scale * scale)
        r.fail("a sphere under a non-uniform scale is not supported");
  SubScene* sub = current_sub_scene();
  Sphere s;
  s.name = fs::path(r.path()).filename().string() + ":" + std::to_string(r.line());
  s.group = sub ? sub->name : "";
  s.center = to_space(centre);
  s.radius = float(radius * scale);
  s.material = material_index(-1);
  (sub ? sub->spheres : out_.scene.spheres).push_back(s);
}

// `tpa N`: N keys, each a time and 3 rows of x y z nx ny nz (docs/bart-format.md, "Animated
// triangles"). Every `tpa` of one space goes into that space's deforming sub-scene.
void Parser::animated_triangle(Reader& r) {
  const long n = r.count("animated triangle key count", 1);
  std::vector<AffTriangleKey> keys(static_cast<size_t>(n));
  const glm::dmat3 normal_from_local = glm::transpose(glm::inverse(glm::dmat3(blocks_.back().space_from_local)));
  for (AffTriangleKey& k : keys) {
    k.time = float(r.number("animated triangle key time"));
    if (&k != keys.data() && k.time < (&k - 1)->time)
      r.fail("animated triangle key times must not decrease (" + std::to_string((&k - 1)->time) + " then " +
             std::to_string(k.time) + ")");
    for (int c = 0; c < 3; ++c) {
      const DVec3 p = r.vec3("animated triangle vertex");
      const DVec3 nrm = r.vec3("animated triangle normal");
      // BART's reference keeps every real as a 32-bit float.
      k.position[c] = to_space(DVec3(as_float(p.x), as_float(p.y), as_float(p.z)));
      k.normal[c] = Vec3(normal_from_local * DVec3(as_float(nrm.x), as_float(nrm.y), as_float(nrm.z)));
      if (!within_coordinate_limit(k.position[c])) r.fail("an animated triangle vertex beyond ±1e18");
    }
  }
  const int transform = blocks_.back().transform;
  auto [it, added] = tpa_by_transform_.try_emplace(transform, out_.animated_triangles.size());
  if (added) {
    const std::string name = transform < 0 ? "tpa" : out_.transforms[size_t(transform)].name + "/tpa";
    AffAnimatedTriangles set;
    set.sub_scene = uint32_t(out_.scene.sub_scenes.size());
    set.first_key.push_back(0);
    out_.animated_triangles.push_back(std::move(set));
    SubScene sub{name, {}, {}};
    sub.meshes.emplace_back();
    MeshObject& o = sub.meshes.back();
    o.name = name;
    o.group = name;
    o.mesh.source = r.path() + ":" + std::to_string(r.line());
    out_.scene.sub_scenes.push_back(std::move(sub));
    Instance instance;
    instance.name = name;
    instance.sub_scene = out_.animated_triangles.back().sub_scene;
    if (transform >= 0) out_.transforms[size_t(transform)].tpa_instance = int(out_.scene.instances.size());
    out_.scene.instances.push_back(instance);
  }
  AffAnimatedTriangles& set = out_.animated_triangles[it->second];
  MeshObject& o = out_.scene.sub_scenes[set.sub_scene].meshes[0];
  const uint32_t v = uint32_t(o.mesh.positions.size());
  const bool mirrored = glm::determinant(glm::dmat3(blocks_.back().space_from_local)) < 0.0;
  o.mesh.triangles.push_back(mirrored ? glm::uvec3(v, v + 2, v + 1) : glm::uvec3(v, v + 1, v + 2));
  o.triangle_material.push_back(material_index(-1));
  Vec3 position[3], normal[3];
  evaluate_animated_triangle(keys.data(), keys.size(), out_.start_time, position, normal);
  for (int c = 0; c < 3; ++c) {
    o.mesh.positions.push_back(position[c]);
    o.mesh.normals.push_back(normal[c]);
  }
  set.keys.insert(set.keys.end(), keys.begin(), keys.end());
  set.first_key.push_back(uint32_t(set.keys.size()));
}

// Checks braces, binds names to `k` blocks and derives the settings the file implies.
void Parser::finish(const std::string& root) {
  if (blocks_.size() > 1)
    throw InputError(blocks_.back().path, blocks_.back().line, "this block is never closed with '}'");
  std::vector<bool> used(out_.animations.size(), false);
  const auto bind = [&](const std::string& name) {
    const auto it = animation_by_name_.find(name);
    if (it == animation_by_name_.end()) return -1;
    used[size_t(it->second)] = true;
    return it->second;
  };
  for (AffTransform& t : out_.transforms) t.animation = bind(t.name);
  for (const auto& [name, light] : named_lights_) {
    const int a = bind(name);
    if (a >= 0) out_.animated_lights.push_back({light, a});
  }
  out_.camera_animation = bind("camera");
  for (size_t i = 0; i < used.size(); ++i)
    if (!used[i])
      log_warn(animation_sites_[i].path + ":" + std::to_string(animation_sites_[i].line) +
               ": keyframes 'k " + out_.animations[i].name + "' animate no 'x', 'la' or camera");

  out_.scene.source = root;
  out_.scene.camera = out_.view_camera;
  out_.scene.settings.ambient = out_.ambient_light * float(ambient_ratios_.empty() ? 1.0 : median(ambient_ratios_));
}

}  // namespace

// --- AffAnimation / AffScene ---------------------------------------------------------------

glm::dmat4 AffAnimation::matrix(double seconds) const {
  const DVec3 t = translation.empty() ? DVec3(0.0) : translation[0].evaluate(seconds);
  const glm::dmat3 r = rotation.empty() ? glm::dmat3(1.0) : rotation[0].evaluate(seconds);
  const DVec3 s = scale.empty() ? DVec3(1.0) : scale[0].evaluate(seconds);
  return trs(t, r, s);
}

double AffScene::frame_time(int frame) const {
  if (frame_count <= 1) return start_time;
  return start_time + frame * (end_time - start_time) / (frame_count - 1);
}

// The parent's space from transforms[index]'s at `seconds`: the static chain, then the animation.
glm::dmat4 AffScene::parent_from_transform(size_t index, double seconds) const {
  const AffTransform& t = transforms[index];
  if (t.animation < 0) return t.parent_from_block;
  return t.parent_from_block * animations[size_t(t.animation)].matrix(seconds);
}

glm::dmat4 AffScene::world_from_transform(size_t index, double seconds) const {
  const AffTransform& t = transforms[index];
  const glm::dmat4 parent = t.parent < 0 ? glm::dmat4(1.0) : world_from_transform(size_t(t.parent), seconds);
  return parent * parent_from_transform(index, seconds);
}

void AffScene::apply(double seconds, Scene& target) const {
  require_finite_time(seconds, "AFF animation");
  // Parents come before children, so one pass evaluates every chain once.
  std::vector<glm::dmat4> world(transforms.size());
  for (size_t i = 0; i < transforms.size(); ++i) {
    const AffTransform& t = transforms[i];
    const glm::dmat4 parent = t.parent < 0 ? glm::dmat4(1.0) : world[size_t(t.parent)];
    world[i] = parent * parent_from_transform(i, seconds);
    if (t.instance < 0) continue;
    ZK_ASSERT(size_t(t.instance) < target.instances.size(), "the scene is this AFF scene (or a copy of it)");
    target.instances[size_t(t.instance)].world_from_object = glm::mat4(world[i]);
  }

  // The camera looks down its local −z with +y up (docs/bart-format.md, "Camera and lights").
  target.camera = view_camera;
  if (camera_animation >= 0) {
    const AffAnimation& a = animations[size_t(camera_animation)];
    if (!a.translation.empty()) target.camera.position = Vec3(a.translation[0].evaluate(seconds));
    if (!a.rotation.empty()) {
      const glm::dmat3 r = a.rotation[0].evaluate(seconds);
      target.camera.forward = Vec3(glm::normalize(-r[2]));
      target.camera.up = Vec3(glm::normalize(r[1]));
    }
  }
  for (const AffAnimatedLight& l : animated_lights) {
    const AffAnimation& a = animations[size_t(l.animation)];
    if (!a.translation.empty()) target.lights[size_t(l.light)].position = Vec3(a.translation[0].evaluate(seconds));
  }
  for (size_t i = 0; i < transforms.size(); ++i)
    if (transforms[i].tpa_instance >= 0)
      target.instances[size_t(transforms[i].tpa_instance)].world_from_object = glm::mat4(world[i]);
  for (const AffAnimatedTriangles& set : animated_triangles) {
    Mesh& mesh = target.sub_scenes.at(set.sub_scene).meshes.at(0).mesh;
    ZK_ASSERT(mesh.positions.size() == 3 * set.triangle_count(), "the scene is this AFF scene (or a copy of it)");
    for (size_t t = 0; t < set.triangle_count(); ++t)
      evaluate_animated_triangle(set.keys.data() + set.first_key[t], set.first_key[t + 1] - set.first_key[t], seconds,
                                 &mesh.positions[3 * t], &mesh.normals[3 * t]);
  }
}

void evaluate_animated_triangle(const AffTriangleKey* keys, size_t count, double seconds, Vec3 position[3],
                                Vec3 normal[3]) {
  ZK_ASSERT(count > 0, "an animated triangle without keys");
  // The first key with a time after t: the pair is (b - 1, b).
  const AffTriangleKey* b =
      std::upper_bound(keys, keys + count, seconds, [](double t, const AffTriangleKey& k) { return t < k.time; });
  if (b == keys || b == keys + count) {  // t before the first time (or at it, with one key), or at/after the last
    const AffTriangleKey& k = b == keys ? keys[0] : keys[count - 1];
    for (int c = 0; c < 3; ++c) {
      position[c] = k.position[c];
      const float len = glm::length(k.normal[c]);
      normal[c] = len > 0.0f ? k.normal[c] / len : Vec3(0.0f);
    }
    return;
  }
  const AffTriangleKey& a = *(b - 1);
  const double s = (seconds - double(a.time)) / (double(b->time) - double(a.time));  // a.time <= t < b.time
  for (int c = 0; c < 3; ++c) {
    const DVec3 p = DVec3(a.position[c]) + s * (DVec3(b->position[c]) - DVec3(a.position[c]));
    const DVec3 n = DVec3(a.normal[c]) + s * (DVec3(b->normal[c]) - DVec3(a.normal[c]));
    const double len = glm::length(n);
    position[c] = Vec3(p);
    normal[c] = len > 0.0 ? Vec3(n / len) : Vec3(0.0f);
  }
}

AffScene load_aff(const std::string& path) {
  AffScene out;
  Parser parser(out, path);
  parser.parse_file(path, 0);
  parser.finish(path);
  out.apply(out.start_time, out.scene);
  return out;
}

}  // namespace zrak
