// Model files with their materials. How each format's material becomes zrak's Material
// (docs/architecture.md, "Shading model": C colour, kd, ks, n, kr, g, kt, η, σ);
// docs/scene-format.md points here.
//
// Every format (what Assimp 5.2 exposes)
//   - One MeshObject per file, named after the file's stem: every triangle part merged (as
//     load_mesh does), point and line parts dropped. Materials that no triangle uses are not
//     appended; the others are appended to scene.materials in Assimp's order, named
//     "<file name>:<material name>" (e.g. "cornell_box.obj:white").
//   - Texture paths are resolved relative to the model file's directory ('\' read as '/').
//     When that exact name does not exist, a file in that directory whose name differs only in
//     letter case is used (3DS files written on Windows say "TEST.PNG" for test.png). No file:
//     InputError naming the model file and the texture path as written.
//   - Embedded textures (GLB, glTF with data URIs, FBX: Assimp's path "*N") are decoded from
//     memory by OpenImageIO (PNG, JPEG, … as their format hint says) and named "<model>:*N"
//     in scene.textures; an uncompressed embedded bitmap (Assimp's mHeight > 0, old formats
//     only) is skipped with a log_warn and the parameter keeps its constant.
//   - A texture's Assimp mapping mode (wrap/clamp/mirror; glTF's sampler) becomes its
//     TextureWrap (u's mode when u and v differ, with a warning); its UV transform's scaling
//     and translation become uv_scale/uv_offset (a rotation is ignored, with a warning). Only
//     UV channel 0 exists in a Mesh. Assimp flips glTF's v, so v = 0 is the bottom everywhere.
//   - Per-vertex colours (PLY, OBJ's "v x y z r g b", glTF COLOR_0) are ignored: the shading
//     model (docs/architecture.md, "Shading model") has no vertex colour; such a file is
//     shaded with its material (a PLY's: white, as Assimp gave it).
//   - OBJ's emission (Ke) is ignored here; the OBJ convention (obj_convention.cpp) reads Ke for
//     its light objects. glTF's emissive is the material's emission (below).
//
// OBJ/MTL, 3DS, PLY and every non-glTF format: the Phong keys
//   color      = Kd  ($clr.diffuse), × map_Kd (aiTextureType_DIFFUSE, RGB);   kd = 1
//   ks         = mean(Ks) ($clr.specular) × 3DS shininess strength ($mat.shinpercent, 1 when
//                absent), × map_Ks (aiTextureType_SPECULAR, greyscale)
//   shininess  = Ns ($mat.shininess); absent or <= 0: zrak's default (32)
//   kt         = 1 - d ($mat.opacity; Assimp turns "Tr t" into d = 1 - t), clamped to [0, 1];
//                with map_d (aiTextureType_OPACITY) kt = 1 - d · map_d, stored as a greyscale
//                texture of those values (its Texture::path says so) with constant 1
//   η (ior)    = Ni ($mat.refracti) when illum is 4, 6 or 7; otherwise 1 (a dissolved
//                surface without refraction lets rays through unbent)
//   kr         = for illum 3, 5 or 7 (mirror): mean(Ks) × strength, or 1 when that is 0;
//                gloss 0. Fresnel (illum 5, 7) is not modelled: kr is constant.
//   Ka is ignored (ambient is global, RenderSettings::ambient).
//   illum: Assimp 5.2's AI_MATKEY_SHADING_MODEL does NOT carry it (it maps illum 0/1/2 to
//   aiShadingMode_NoShading/Gouraud/Phong and every other value, 3…10, to Gouraud, as a
//   probe of 5.2.5 shows); the file's number is kept in
//   AI_MATKEY_OBJ_ILLUM ("$mat.illum", assimp/ObjMaterial.h), which is what is read here. Only
//   OBJ has it; 3DS/PLY materials are therefore never mirrors or refractive.
//
// glTF 2.0 (.gltf, .glb), static: metallic-roughness mapped to Phong, an approximation, per
// texel. What Assimp 5.2 does not expose (KHR_texture_transform, texCoord overrides,
// normalTexture.scale, occlusionTexture.strength, KHR_materials_emissive_strength, the
// transmission texture's textureInfo) is read from the file's JSON (read_gltf_json), matched
// to Assimp's material by index (and name, when the JSON has one).
//   color      = base colour factor ($clr.base, else $clr.diffuse), × base colour texture
//                (aiTextureType_BASE_COLOR, else DIFFUSE; sRGB)
//   m          = metallicFactor × metallicRoughness texture B; r = roughnessFactor × its G
//                (factors default to 1; the texture, aiTextureType_UNKNOWN in Assimp 5.2, is
//                read linearly, as data)
//   kd = 1 - m;  kr = m (a metal is a mirror of its surroundings);
//   gloss      = r² · 45° (in radians: r² · π/4): a rough metal blurs its reflection
//   ks = 1 - r;  shininess = 2 / r⁴ - 2 (the Beckmann/Phong equivalence), clamped to [1, 10000]
//                With a metallicRoughness texture, each of these five is a greyscale texture
//                baked at load from its texels by these formulas (constant 1), named
//                "FILE [metallicRoughness m M r R: PARAM]".
//   occlusion  = 1 + strength · (occlusionTexture R - 1) (glTF's lerp; aiTextureType_LIGHTMAP;
//                linear), baked likewise
//   emission   = emissiveFactor × KHR_materials_emissive_strength × emissiveTexture (sRGB)
//   normal_map = normalTexture (aiTextureType_NORMALS; linear, RGB as stored), constant its
//                scale; the mesh keeps the file's TANGENTs, the rest computed (mesh.h)
//   alpha      = base colour factor's alpha ($mat.opacity) × the base colour texture's alpha
//                (baked greyscale, when alphaMode is not OPAQUE); alpha_mode, alpha_cutoff
//                ($mat.gltf.alphaMode, $mat.gltf.alphaCutoff; default 0.5)
//   kt, η      = KHR_materials_transmission's factor (× its texture's R), η = KHR_materials_ior
//                (default 1.5); else for alphaMode BLEND kt = 1 - alpha per texel with η = 1
//                (it lets the rest through unbent); else kt = 0, η = the ior
//   KHR_texture_transform on any of these textures: uv_scale, uv_rotation, uv_offset
//   (apply_transform below); Assimp's own UV transform for glTF is not used.
#include "host/scene/model.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include <assimp/GltfMaterial.h>
#include <assimp/ObjMaterial.h>
#include <assimp/material.h>

#include "host/core/check.h"
#include "host/core/image_io.h"
#include "host/core/log.h"
#include "host/scene/assimp_import.h"
#include "host/scene/gltf_check.h"
#include "host/scene/model_materials.h"
#include "host/scene/texture.h"

namespace zrak {
namespace {

namespace fs = std::filesystem;

constexpr float kPi = 3.14159265358979323846f;
constexpr float kMaxShininess = 10000.0f;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_gltf(const std::string& path) {
  const std::string ext = lower(fs::path(path).extension().string());
  return ext == ".gltf" || ext == ".glb";
}

float mean(const Vec3& c) { return (c.x + c.y + c.z) / 3.0f; }

bool get_float(const aiMaterial& m, const char* key, unsigned type, unsigned index, float& out) {
  ai_real v = 0;
  if (m.Get(key, type, index, v) != AI_SUCCESS) return false;
  out = static_cast<float>(v);
  return true;
}

bool get_color(const aiMaterial& m, const char* key, unsigned type, unsigned index, Vec3& out) {
  aiColor3D c;
  if (m.Get(key, type, index, c) != AI_SUCCESS) return false;
  out = Vec3(c.r, c.g, c.b);
  return true;
}

// `dir`/`name`, or a file in `dir` whose name differs from `name` only in letter case
// (3DS files written on Windows say "TEST.PNG" for test.png); "" when neither exists.
std::string file_in(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  const fs::path exact = dir / name;
  if (fs::is_regular_file(exact, ec)) return exact.string();
  const std::string wanted = lower(name);
  const fs::path where = dir.empty() ? fs::path(".") : dir;
  if (fs::is_directory(where, ec))
    for (const fs::directory_entry& e : fs::directory_iterator(where, ec))
      if (e.is_regular_file(ec) && lower(e.path().filename().string()) == wanted) return (dir / e.path().filename()).string();
  return "";
}

}  // namespace

std::string find_model_texture(const std::string& model_path, const std::string& written, std::string* looked) {
  std::string name = written;
  std::replace(name.begin(), name.end(), '\\', '/');
  const fs::path model_dir = fs::path(model_path).parent_path();
  fs::path p(name);
  if (p.is_relative()) p = model_dir / p;
  p = p.lexically_normal();
  // 1. As written, relative to the model.
  std::string found = p.has_filename() ? file_in(p.parent_path(), p.filename().string()) : "";
  // 2. Its bare name beside the model ("data/Wood.bmp" or "C:\art\Wood.bmp" for Wood.bmp).
  const fs::path beside = model_dir / p.filename();
  if (found.empty() && p.has_filename() && beside.lexically_normal() != p)
    found = file_in(model_dir, p.filename().string());
  if (looked != nullptr) {
    *looked = p.string();
    if (p.has_filename() && beside.lexically_normal() != p) *looked += ", then " + beside.string();
  }
  if (!found.empty() && found != p.string())
    log_debug(model_path + ": texture '" + printable_name(written) + "' found as " + printable_name(found));
  return found;
}

void texture_unusable(const Scene& scene, const std::string& model_path, const std::string& what) {
  if (scene.strict) throw InputError(model_path, what);
  log_warn(model_path + ": " + what + "; using the material's constant value (--strict makes this an error)");
}

namespace {

TextureWrap wrap_of(aiTextureMapMode mode) {
  switch (mode) {
    case aiTextureMapMode_Clamp: return TextureWrap::kClamp;
    case aiTextureMapMode_Mirror: return TextureWrap::kMirror;
    default: return TextureWrap::kRepeat;  // Wrap, and Decal (no zrak equivalent)
  }
}

// A material's first texture of `type`, if any, as a resolved file (or nothing for an
// embedded one), with its wrap mode and UV transform.
struct TextureRef {
  std::string model;                   // the model file that names it
  std::string what;                    // "material 'M': texture 'T'", for messages
  std::string file;                    // the file, or "MODEL:*N" for an embedded image
  const aiTexture* embedded = nullptr;  // owned by the aiScene
  TextureWrap wrap = TextureWrap::kRepeat;
  Vec2 uv_scale{1.0f}, uv_offset{0.0f};
};

bool find_texture(const Scene& scene, const std::string& model_path, const aiScene& ai, const aiMaterial& m,
                  aiTextureType type, TextureRef& ref, bool assimp_transform = true) {
  ref = TextureRef{};
  if (m.GetTextureCount(type) == 0) return false;
  aiString written;
  unsigned uv_index = 0;
  // GetTexture writes the U and the V mode: two entries.
  aiTextureMapMode mode[2] = {aiTextureMapMode_Wrap, aiTextureMapMode_Wrap};
  if (m.GetTexture(type, 0, &written, nullptr, &uv_index, nullptr, nullptr, mode) != AI_SUCCESS)
    return false;
  const std::string name = written.C_Str();
  const std::string what = model_path + ": material '" + printable_name(m.GetName().C_Str()) + "'";
  ref.model = model_path;
  ref.what = std::string("material '") + printable_name(m.GetName().C_Str()) + "': " +
             aiTextureTypeToString(type) + " texture '" + printable_name(name) + "'";
  if (wrap_of(mode[0]) != wrap_of(mode[1]))
    log_warn(what + ": texture '" + name +
             "' wraps differently in u and v; zrak uses the u mode for both");
  if (uv_index != 0)
    log_warn(what + ": texture '" + printable_name(name) + "' uses UV channel " + std::to_string(uv_index) +
             "; zrak keeps only channel 0");
  if (!name.empty() && name[0] == '*') {
    ref.embedded = ai.GetEmbeddedTexture(name.c_str());
    if (ref.embedded == nullptr) {
      texture_unusable(scene, model_path, ref.what + ": the file has no embedded texture " + printable_name(name));
      return false;
    }
    if (ref.embedded->mHeight != 0) {
      log_warn(what + ": embedded texture " + name + " (" + aiTextureTypeToString(type) +
               ") is stored uncompressed, which zrak does not read; using the constant value");
      return false;
    }
    ref.file = model_path + ":" + name;
  } else {
    std::string looked;
    ref.file = find_model_texture(model_path, name, &looked);
    if (ref.file.empty()) {
      texture_unusable(scene, model_path, ref.what + " not found (looked for " + printable_name(looked) + ")");
      return false;
    }
  }
  ref.wrap = wrap_of(mode[0]);
  aiUVTransform t;
  if (assimp_transform && m.Get(AI_MATKEY_UVTRANSFORM(type, 0), t) == AI_SUCCESS) {
    ref.uv_scale = Vec2(t.mScaling.x, t.mScaling.y);
    ref.uv_offset = Vec2(t.mTranslation.x, t.mTranslation.y);
    if (t.mRotation != 0.0f)
      log_warn(what + ": texture '" + printable_name(name) + "' has a UV rotation, which is ignored");
  }
  return true;
}

// The texels of a file, or of an embedded (compressed: PNG, JPEG, …) image.
Texture load_ref(const TextureRef& ref, int channels) {
  if (ref.embedded == nullptr) return load_texture(ref.file, channels, ref.wrap);
  int width = 0, height = 0;
  // A compressed aiTexture holds mWidth bytes; achFormatHint is the file extension.
  const aiTexture& e = *ref.embedded;
  const std::vector<float> rgb =
      read_image_from_memory(ref.file, e.pcData, e.mWidth, e.achFormatHint, width, height);
  return make_texture(ref.file, width, height, rgb, channels, ref.wrap);
}

// Index in scene.textures of `ref` with `channels`, loaded on first use; -1 (after
// texture_unusable) when the file cannot be read.
int add_ref(Scene& scene, const TextureRef& ref, int channels) {
  try {
    if (ref.embedded == nullptr) return add_texture(scene, ref.file, channels, ref.wrap);
    for (size_t i = 0; i < scene.textures.size(); ++i) {
      const Texture& t = scene.textures[i];
      if (t.path == ref.file && t.channels == channels && t.wrap == ref.wrap)
        return static_cast<int>(i);
    }
    scene.textures.push_back(load_ref(ref, channels));
    return static_cast<int>(scene.textures.size() - 1);
  } catch (const InputError& e) {
    texture_unusable(scene, ref.model, ref.what + " cannot be used: " + e.what());
    return -1;
  }
}

void attach(MaterialParam& param, Scene& scene, const TextureRef& ref, int channels) {
  const int texture = add_ref(scene, ref, channels);
  if (texture < 0) return;
  param.texture = texture;
  param.uv_scale = ref.uv_scale;
  param.uv_offset = ref.uv_offset;
}

// kt = 1 - d · map_d as a texture of its own (constant 1), keyed by file and d; -1 as add_ref.
int transmission_from_alpha(Scene& scene, const TextureRef& ref, float d) {
  std::ostringstream key;
  key << ref.file << " [map_d as kt = 1 - " << d << " * value]";
  for (size_t i = 0; i < scene.textures.size(); ++i)
    if (scene.textures[i].path == key.str() && scene.textures[i].wrap == ref.wrap)
      return static_cast<int>(i);
  Texture t;
  try {
    t = load_ref(ref, 1);
  } catch (const InputError& e) {
    texture_unusable(scene, ref.model, ref.what + " cannot be used: " + e.what());
    return -1;
  }
  for (float& v : t.texels) v = std::clamp(1.0f - d * v, 0.0f, 1.0f);
  build_mip_levels(t);  // of the new texels
  t.path = key.str();
  scene.textures.push_back(std::move(t));
  return static_cast<int>(scene.textures.size() - 1);
}

Material from_phong(const std::string& path, const aiScene& ai, const aiMaterial& m, Scene& scene) {
  Material mat;
  TextureRef ref;

  // Diffuse
  get_color(m, AI_MATKEY_COLOR_DIFFUSE, mat.color.constant);
  mat.kd = MaterialParam::value(1.0f);
  if (find_texture(scene, path, ai, m, aiTextureType_DIFFUSE, ref)) attach(mat.color, scene, ref, 3);

  // Specular highlight
  Vec3 specular(0.0f);
  get_color(m, AI_MATKEY_COLOR_SPECULAR, specular);
  float strength = 1.0f;
  get_float(m, AI_MATKEY_SHININESS_STRENGTH, strength);
  const float ks = std::max(0.0f, mean(specular) * strength);
  mat.ks = MaterialParam::value(ks);
  if (find_texture(scene, path, ai, m, aiTextureType_SPECULAR, ref)) attach(mat.ks, scene, ref, 1);
  float ns = 0.0f;
  if (get_float(m, AI_MATKEY_SHININESS, ns) && ns > 0.0f) mat.shininess = MaterialParam::value(ns);

  // Transmission: dissolve, with refraction only where illum asks for it
  int illum = 2;
  m.Get(AI_MATKEY_OBJ_ILLUM, illum);
  float d = 1.0f;
  get_float(m, AI_MATKEY_OPACITY, d);
  d = std::clamp(std::isfinite(d) ? d : 1.0f, 0.0f, 1.0f);
  mat.kt = MaterialParam::value(1.0f - d);
  if (find_texture(scene, path, ai, m, aiTextureType_OPACITY, ref)) {
    const int texture = transmission_from_alpha(scene, ref, d);
    if (texture >= 0) {
      mat.kt = MaterialParam::value(1.0f);
      mat.kt.texture = texture;
      mat.kt.uv_scale = ref.uv_scale;
      mat.kt.uv_offset = ref.uv_offset;
    }
  }
  if (illum == 4 || illum == 6 || illum == 7) {
    float ni = 1.0f;
    get_float(m, AI_MATKEY_REFRACTI, ni);
    if (!(ni > 0.0f) || !std::isfinite(ni))
      throw InputError(path, std::string("material '") + m.GetName().C_Str() +
                                 "': index of refraction Ni must be > 0");
    mat.ior = MaterialParam::value(ni);
  }

  // Mirror
  if (illum == 3 || illum == 5 || illum == 7) mat.kr = MaterialParam::value(ks > 0.0f ? ks : 1.0f);
  return mat;
}

// --- glTF 2.0 ------------------------------------------------------------------------------

// What a glTF textureInfo says beyond Assimp: KHR_texture_transform and the factor beside the
// index (normalTexture.scale, occlusionTexture.strength).
struct GltfTextureInfo {
  bool present = false;       // the material names this texture in the JSON
  Vec2 offset{0.0f}, scale{1.0f};
  float rotation = 0.0f;      // radians, the extension's sense (glTF's v-down frame)
  int tex_coord = 0;          // after the extension's override
  float factor = 1.0f;        // normalTexture.scale or occlusionTexture.strength
};

float json_number(const nlohmann::json& j, const char* key, float fallback) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return fallback;
  const float v = static_cast<float>(it->get<double>());
  return std::isfinite(v) ? v : fallback;
}

Vec2 json_vec2(const nlohmann::json& j, const char* key, Vec2 fallback) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_array() || it->size() != 2 || !(*it)[0].is_number() || !(*it)[1].is_number())
    return fallback;
  const Vec2 v(static_cast<float>((*it)[0].get<double>()), static_cast<float>((*it)[1].get<double>()));
  return std::isfinite(v.x) && std::isfinite(v.y) ? v : fallback;
}

GltfTextureInfo texture_info(const nlohmann::json& info, const char* factor_key) {
  GltfTextureInfo t;
  if (!info.is_object()) return t;
  t.present = true;
  t.tex_coord = static_cast<int>(json_number(info, "texCoord", 0.0f));
  if (factor_key) t.factor = json_number(info, factor_key, 1.0f);
  const auto ext = info.find("extensions");
  if (ext != info.end() && ext->is_object()) {
    const auto tt = ext->find("KHR_texture_transform");
    if (tt != ext->end() && tt->is_object()) {
      t.offset = json_vec2(*tt, "offset", t.offset);
      t.scale = json_vec2(*tt, "scale", t.scale);
      t.rotation = json_number(*tt, "rotation", 0.0f);
      t.tex_coord = static_cast<int>(json_number(*tt, "texCoord", static_cast<float>(t.tex_coord)));
    }
  }
  return t;
}

// The glTF JSON material `index`, or null (no JSON, or Assimp's default material past the end).
nlohmann::json gltf_material(const nlohmann::json& doc, unsigned index) {
  if (!doc.is_object()) return nullptr;
  const auto it = doc.find("materials");
  if (it == doc.end() || !it->is_array() || index >= it->size() || !(*it)[index].is_object()) return nullptr;
  return (*it)[index];
}

const nlohmann::json& member(const nlohmann::json& j, const char* key) {
  static const nlohmann::json none;
  if (!j.is_object()) return none;
  const auto it = j.find(key);
  return it == j.end() ? none : *it;
}

// KHR_texture_transform's st = T · R · S · uv in glTF's frame (v down; R = [c s; -s c], the
// matrix that the extension's example and implementations such as CesiumGltf use: u' = u·c +
// v·s, v' = -u·s + v·c) as zrak's uv_scale, uv_rotation, uv_offset in its v-up frame (Assimp
// flips glTF's v): with F(u, v) = (u, 1 - v), F∘M∘F is R(-θ) · S · uv + (tx + sy·sin θ,
// 1 - ty - sy·cos θ) (material.h).
void apply_transform(MaterialParam& p, const GltfTextureInfo& t) {
  p.uv_scale = t.scale;
  p.uv_rotation = -t.rotation;
  p.uv_offset = Vec2(t.offset.x + t.scale.y * std::sin(t.rotation),
                     1.0f - t.offset.y - t.scale.y * std::cos(t.rotation));
}

// A glTF texture's texels (RGBA), decoded once per load: colour textures from sRGB, data
// textures (metallic-roughness, occlusion, normal) as stored.
struct Rgba {
  int width = 0, height = 0;
  std::vector<float> px;  // 4 per texel, rows top to bottom
};

class GltfTextures {
 public:
  GltfTextures(Scene& scene) : scene_(scene) {}

  const Rgba& texels(const TextureRef& ref, bool srgb) {
    const std::string key = ref.file + (srgb ? " srgb" : " data");
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    Rgba r;
    ImageRead how;
    how.srgb = srgb;
    how.alpha = true;
    if (ref.embedded == nullptr) {
      r.px = read_image_as(ref.file, r.width, r.height, how);
    } else {
      const aiTexture& e = *ref.embedded;
      r.px = read_image_from_memory_as(ref.file, e.pcData, e.mWidth, e.achFormatHint, r.width, r.height, how);
    }
    return cache_.emplace(key, std::move(r)).first->second;
  }

  // A texture computed per texel from `ref`'s RGBA by `fn` (1 or 3 values out), named
  // "FILE [what]" in scene.textures and made once per name and wrap mode; -1 (after
  // texture_unusable) when the image cannot be read.
  template <typename Fn>
  int derived(const TextureRef& ref, bool srgb, const std::string& what, int channels, Fn fn) {
    const std::string name = ref.file + " [" + what + "]";
    for (size_t i = 0; i < scene_.textures.size(); ++i)
      if (scene_.textures[i].path == name && scene_.textures[i].wrap == ref.wrap) return static_cast<int>(i);
    const Rgba* read = nullptr;
    try {
      read = &texels(ref, srgb);
    } catch (const InputError& e) {
      texture_unusable(scene_, ref.model, ref.what + " cannot be used: " + e.what());
      return -1;
    }
    const Rgba& src = *read;
    const size_t n = size_t(src.width) * size_t(src.height);
    std::vector<float> rgb(n * 3);
    for (size_t i = 0; i < n; ++i) {
      float out[3] = {0.0f, 0.0f, 0.0f};
      fn(&src.px[4 * i], out);
      if (channels == 1) out[1] = out[2] = out[0];
      for (int c = 0; c < 3; ++c) rgb[3 * i + c] = out[c];
    }
    Texture t = make_texture(name, src.width, src.height, rgb, channels, ref.wrap);
    t.data = !srgb;
    scene_.textures.push_back(std::move(t));
    return static_cast<int>(scene_.textures.size() - 1);
  }

 private:
  Scene& scene_;
  std::map<std::string, Rgba> cache_;
};

std::string factor_text(float v) {
  std::ostringstream o;
  o.precision(9);  // every float its own name
  o << v;
  return o.str();
}

// The Phong parameters of a metallic-roughness pair (the table at the top of this file).
struct PhongOfPbr {
  float kd, kr, gloss, ks, shininess;
};
PhongOfPbr phong_of_pbr(float metallic, float roughness) {
  const float m = std::clamp(std::isfinite(metallic) ? metallic : 1.0f, 0.0f, 1.0f);
  const float r = std::clamp(std::isfinite(roughness) ? roughness : 1.0f, 0.0f, 1.0f);
  const float r4 = r * r * r * r;
  return {1.0f - m, m, r * r * kPi / 4.0f, 1.0f - r,
          r4 > 0.0f ? std::clamp(2.0f / r4 - 2.0f, 1.0f, kMaxShininess) : kMaxShininess};
}

Material from_gltf(const std::string& path, const aiScene& ai, unsigned index, const nlohmann::json& doc,
                   Scene& scene) {
  const aiMaterial& m = *ai.mMaterials[index];
  const std::string what = path + ": material '" + m.GetName().C_Str() + "'";
  nlohmann::json jm = gltf_material(doc, index);
  if (!jm.is_null() && jm.contains("name") && jm["name"].is_string() &&
      jm["name"].get<std::string>() != m.GetName().C_Str()) {
    log_warn(what + ": the glTF JSON's material " + std::to_string(index) + " is named '" +
             jm["name"].get<std::string>() + "'; its texture transforms and factors are not used");
    jm = nullptr;
  }
  const nlohmann::json& pbr = member(jm, "pbrMetallicRoughness");
  const nlohmann::json& extensions = member(jm, "extensions");
  GltfTextures textures(scene);
  Material mat;
  TextureRef ref;

  // A texture of `type`: Assimp finds the image; the JSON's textureInfo its transform.
  const auto find = [&](aiTextureType type, const nlohmann::json& info, const char* factor_key,
                        GltfTextureInfo& t) {
    t = texture_info(info, factor_key);
    if (!find_texture(scene, path, ai, m, type, ref, /*assimp_transform=*/false)) return false;
    if (!t.present && factor_key != nullptr) {  // no JSON to read: Assimp's copy of the factor
      if (std::string(factor_key) == "scale")
        get_float(m, AI_MATKEY_GLTF_TEXTURE_SCALE(type, 0), t.factor);
      else
        get_float(m, AI_MATKEY_GLTF_TEXTURE_STRENGTH(type, 0), t.factor);
    }
    if (t.tex_coord != 0)
      log_warn(what + ": a texture uses texture coordinates " + std::to_string(t.tex_coord) +
               " (KHR_texture_transform's texCoord); zrak keeps only TEXCOORD_0");
    return true;
  };
  GltfTextureInfo info;

  // Base colour and its alpha
  Vec3 base(1.0f);
  if (!get_color(m, AI_MATKEY_BASE_COLOR, base)) get_color(m, AI_MATKEY_COLOR_DIFFUSE, base);
  mat.color.constant = base;
  float alpha = 1.0f;
  get_float(m, AI_MATKEY_OPACITY, alpha);  // Assimp: baseColorFactor's alpha
  alpha = std::clamp(std::isfinite(alpha) ? alpha : 1.0f, 0.0f, 1.0f);
  aiString mode_text;
  std::string mode = "OPAQUE";
  if (m.Get("$mat.gltf.alphaMode", 0, 0, mode_text) == AI_SUCCESS) mode = mode_text.C_Str();
  mat.alpha_mode = mode == "MASK" ? AlphaMode::kMask : mode == "BLEND" ? AlphaMode::kBlend : AlphaMode::kOpaque;
  float cutoff = 0.5f;
  if (get_float(m, "$mat.gltf.alphaCutoff", 0, 0, cutoff) && std::isfinite(cutoff)) mat.alpha_cutoff = cutoff;
  mat.alpha = MaterialParam::value(alpha);
  bool base_textured = false;
  TextureRef base_ref;
  GltfTextureInfo base_info;
  if (find(aiTextureType_BASE_COLOR, member(pbr, "baseColorTexture"), nullptr, base_info) ||
      find(aiTextureType_DIFFUSE, member(pbr, "baseColorTexture"), nullptr, base_info)) {
    base_textured = true;
    base_ref = ref;
    mat.color.texture = add_ref(scene, ref, 3);
    apply_transform(mat.color, base_info);
    if (mat.alpha_mode != AlphaMode::kOpaque) {
      mat.alpha.texture = textures.derived(ref, true, "alpha", 1, [](const float* t, float* o) { o[0] = t[3]; });
      apply_transform(mat.alpha, base_info);
    }
  }

  // Metallic-roughness onto diffuse / glossy mirror / highlight, per texel when textured
  float metallic = 1.0f, roughness = 1.0f;
  get_float(m, AI_MATKEY_METALLIC_FACTOR, metallic);
  get_float(m, AI_MATKEY_ROUGHNESS_FACTOR, roughness);
  const PhongOfPbr constant = phong_of_pbr(metallic, roughness);
  mat.kd = MaterialParam::value(constant.kd);
  mat.kr = MaterialParam::value(constant.kr);
  mat.gloss = MaterialParam::value(constant.gloss);
  mat.ks = MaterialParam::value(constant.ks);
  mat.shininess = MaterialParam::value(constant.shininess);
  // Assimp 5.2 files glTF's metallicRoughnessTexture as aiTextureType_UNKNOWN (and as
  // METALNESS/DIFFUSE_ROUGHNESS in later versions).
  if (find(aiTextureType_METALNESS, member(pbr, "metallicRoughnessTexture"), nullptr, info) ||
      find(aiTextureType_UNKNOWN, member(pbr, "metallicRoughnessTexture"), nullptr, info)) {
    const std::string factors = "m " + factor_text(metallic) + " r " + factor_text(roughness);
    const auto map = [&](MaterialParam& p, const char* name, float PhongOfPbr::*field) {
      const int texture = textures.derived(ref, false, std::string("metallicRoughness ") + factors + ": " + name, 1,
                                           [&](const float* t, float* o) {
                                             o[0] = phong_of_pbr(metallic * t[2], roughness * t[1]).*field;
                                           });
      if (texture < 0) return;  // unreadable: the factors' constants stay
      p = MaterialParam::value(1.0f);
      p.texture = texture;
      apply_transform(p, info);
    };
    map(mat.kd, "kd", &PhongOfPbr::kd);
    map(mat.kr, "kr", &PhongOfPbr::kr);
    map(mat.gloss, "gloss", &PhongOfPbr::gloss);
    map(mat.ks, "ks", &PhongOfPbr::ks);
    map(mat.shininess, "shininess", &PhongOfPbr::shininess);
  }

  // Ambient occlusion: 1 + strength · (R - 1), glTF's lerp(1, ao, strength)
  if (find(aiTextureType_LIGHTMAP, member(jm, "occlusionTexture"), "strength", info)) {
    const float strength = info.factor;
    mat.occlusion = MaterialParam::value(1.0f);
    mat.occlusion.texture = textures.derived(ref, false, "occlusion strength " + factor_text(strength), 1,
                                             [&](const float* t, float* o) { o[0] = 1.0f + strength * (t[0] - 1.0f); });
    apply_transform(mat.occlusion, info);
  }

  // Emission: emissiveFactor (× KHR_materials_emissive_strength) × emissiveTexture
  Vec3 emissive(0.0f);
  get_color(m, AI_MATKEY_COLOR_EMISSIVE, emissive);
  const float emissive_strength =
      std::max(0.0f, json_number(member(extensions, "KHR_materials_emissive_strength"), "emissiveStrength", 1.0f));
  mat.emission = MaterialParam::rgb(emissive * emissive_strength);
  if (glm::dot(emissive, emissive) > 0.0f && find(aiTextureType_EMISSIVE, member(jm, "emissiveTexture"), nullptr, info)) {
    mat.emission.texture = add_ref(scene, ref, 3);
    apply_transform(mat.emission, info);
  }

  // Normal map: the texture as stored (0 … 1 per channel; the kernel takes 2·t - 1), its scale
  if (find(aiTextureType_NORMALS, member(jm, "normalTexture"), "scale", info)) {
    mat.normal_map = MaterialParam::value(info.factor);
    mat.normal_map.texture = textures.derived(ref, false, "normal", 3, [](const float* t, float* o) {
      o[0] = t[0], o[1] = t[1], o[2] = t[2];
    });
    apply_transform(mat.normal_map, info);
  }

  // Transmission: KHR_materials_transmission (× its texture's R), else 1 - alpha for BLEND
  float transmission = 0.0f;
  float ior = 1.5f;
  get_float(m, AI_MATKEY_REFRACTI, ior);
  if (!(ior > 0.0f) || !std::isfinite(ior)) ior = 1.5f;
  if (get_float(m, AI_MATKEY_TRANSMISSION_FACTOR, transmission)) {
    transmission = std::clamp(std::isfinite(transmission) ? transmission : 0.0f, 0.0f, 1.0f);
    mat.kt = MaterialParam::value(transmission);
    const nlohmann::json& kt_info = member(member(extensions, "KHR_materials_transmission"), "transmissionTexture");
    if (transmission > 0.0f && find(aiTextureType_TRANSMISSION, kt_info, nullptr, info)) {
      mat.kt.texture = textures.derived(ref, false, "transmission", 1, [](const float* t, float* o) { o[0] = t[0]; });
      apply_transform(mat.kt, info);
    }
    mat.ior = MaterialParam::value(ior);
  } else if (mat.alpha_mode == AlphaMode::kBlend) {
    // A blended surface lets the rest through, unbent.
    mat.kt = MaterialParam::value(1.0f - alpha);
    const int texture = base_textured ? textures.derived(base_ref, true, "kt = 1 - " + factor_text(alpha) + " * alpha", 1,
                                                         [&](const float* t, float* o) { o[0] = 1.0f - alpha * t[3]; })
                                      : -1;
    if (texture >= 0) {
      mat.kt.constant = Vec3(1.0f);
      mat.kt.texture = texture;
      apply_transform(mat.kt, base_info);
    }
    mat.ior = MaterialParam::value(1.0f);
  } else {
    mat.kt = MaterialParam::value(0.0f);
    mat.ior = MaterialParam::value(ior);
  }
  return mat;
}

}  // namespace

std::vector<uint32_t> append_model_materials(const std::string& model_path, const aiScene& ai,
                                             const std::vector<uint32_t>& assimp_material,
                                             Scene& scene) {
  const std::string file_name = fs::path(model_path).filename().string();
  std::map<uint32_t, uint32_t> scene_index;  // Assimp index -> scene.materials index
  // glTF: what Assimp 5.2 does not expose is read from the JSON (texture transforms, …).
  const nlohmann::json gltf = is_gltf(model_path) ? read_gltf_json(model_path) : nlohmann::json(nullptr);
  for (uint32_t a : assimp_material) scene_index[a] = 0;
  for (auto& [a, index] : scene_index) {
    ZK_ASSERT(a < ai.mNumMaterials, "Assimp material index in range");
    const aiMaterial& m = *ai.mMaterials[a];
    Material mat = is_gltf(model_path) ? from_gltf(model_path, ai, a, gltf, scene)
                                        : from_phong(model_path, ai, m, scene);
    mat.name = file_name + ":" + m.GetName().C_Str();
    index = static_cast<uint32_t>(scene.materials.size());
    scene.materials.push_back(std::move(mat));
  }
  std::vector<uint32_t> per_triangle;
  per_triangle.reserve(assimp_material.size());
  for (uint32_t a : assimp_material) per_triangle.push_back(scene_index[a]);
  return per_triangle;
}

MeshObject load_model(const std::string& path, Scene& scene) {
  MeshObject object;
  object.name = fs::path(path).stem().string();

  // A raw .tri file has no materials: the default one.
  if (lower(fs::path(path).extension().string()) == ".tri") {
    object.mesh = load_mesh(path);
    object.triangle_material.assign(object.mesh.triangle_count(), 0);
    return object;
  }

  // A PLY is read by zrak's own reader (load_mesh, ply_reader.h), never by Assimp. Its one
  // material is what Assimp's PLY importer gave every PLY (no name; diffuse and specular
  // white, no shininess, opacity or illum) as from_phong maps it.
  if (lower(fs::path(path).extension().string()) == ".ply") {
    object.mesh = load_mesh(path);
    Material mat;
    mat.name = fs::path(path).filename().string() + ":";
    mat.color.constant = Vec3(1.0f);
    mat.kd = MaterialParam::value(1.0f);
    mat.ks = MaterialParam::value(1.0f);
    mat.kt = MaterialParam::value(0.0f);
    object.triangle_material.assign(object.mesh.triangle_count(), static_cast<uint32_t>(scene.materials.size()));
    scene.materials.push_back(std::move(mat));
    return object;
  }

  const assimp_import::File file = assimp_import::read(path, /*pretransform=*/true);
  std::vector<uint32_t> part_material;  // Assimp's material index per triangle
  object.mesh = assimp_import::merge_parts(path, *file.scene, assimp_import::all_parts(*file.scene),
                                           &part_material);
  validate_mesh(object.mesh);
  assimp_import::require_hittable(object.mesh);

  object.triangle_material = append_model_materials(path, *file.scene, part_material, scene);
  // Tangents serve normal maps only: a model without one keeps none; one with a normal map
  // keeps the file's (glTF TANGENT, through Assimp) and gets the others computed.
  if (std::none_of(object.triangle_material.begin(), object.triangle_material.end(),
                   [&](uint32_t m) { return scene.materials[m].normal_map.texture >= 0; }))
    object.mesh.tangents = {};
  else
    compute_tangents(object.mesh);
  return object;
}

}  // namespace zrak
