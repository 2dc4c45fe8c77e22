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
//   - Emission (OBJ Ke, glTF emissive) is not a surface parameter of that model and is ignored
//     here; the OBJ convention (obj_convention.cpp) reads Ke for its light objects.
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
// glTF 2.0 (.gltf, .glb), static: metallic-roughness mapped to Phong, an approximation
//   color      = base colour ($clr.base, else $clr.diffuse), × base colour texture
//                (aiTextureType_BASE_COLOR, else DIFFUSE; usually embedded, see above)
//   m          = metallicFactor (glTF default 1); r = roughnessFactor (glTF default 1)
//   kd = 1 - m;  kr = m (a metal is a mirror of its surroundings);
//   gloss      = r² · 45° (in radians: r² · π/4): a rough metal blurs its reflection
//   ks = 1 - r;  shininess = 2 / r⁴ - 2 (the Beckmann/Phong equivalence), clamped to [1, 10000]
//   kt         = transmission factor (KHR_materials_transmission), else 1 - alpha for
//                alphaMode BLEND, else 0;   η = ior (KHR_materials_ior), default 1.5
//   metallicRoughness, normal, occlusion and emissive textures are not used.
#include "host/scene/model.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include <assimp/ObjMaterial.h>
#include <assimp/material.h>

#include "host/core/check.h"
#include "host/core/image_io.h"
#include "host/core/log.h"
#include "host/scene/assimp_import.h"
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
                  aiTextureType type, TextureRef& ref) {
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
  if (m.Get(AI_MATKEY_UVTRANSFORM(type, 0), t) == AI_SUCCESS) {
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

Material from_gltf(const std::string& path, const aiScene& ai, const aiMaterial& m, Scene& scene) {
  Material mat;
  TextureRef ref;

  // Base colour
  if (!get_color(m, AI_MATKEY_BASE_COLOR, mat.color.constant))
    get_color(m, AI_MATKEY_COLOR_DIFFUSE, mat.color.constant);
  if (find_texture(scene, path, ai, m, aiTextureType_BASE_COLOR, ref) ||
      find_texture(scene, path, ai, m, aiTextureType_DIFFUSE, ref))
    attach(mat.color, scene, ref, 3);

  // Metallic-roughness onto diffuse / glossy mirror / highlight
  float metallic = 1.0f, roughness = 1.0f;
  get_float(m, AI_MATKEY_METALLIC_FACTOR, metallic);
  get_float(m, AI_MATKEY_ROUGHNESS_FACTOR, roughness);
  metallic = std::clamp(std::isfinite(metallic) ? metallic : 1.0f, 0.0f, 1.0f);
  roughness = std::clamp(std::isfinite(roughness) ? roughness : 1.0f, 0.0f, 1.0f);
  mat.kd = MaterialParam::value(1.0f - metallic);
  mat.kr = MaterialParam::value(metallic);
  mat.gloss = MaterialParam::value(roughness * roughness * kPi / 4.0f);
  mat.ks = MaterialParam::value(1.0f - roughness);
  const float r4 = roughness * roughness * roughness * roughness;
  mat.shininess =
      MaterialParam::value(r4 > 0.0f ? std::clamp(2.0f / r4 - 2.0f, 1.0f, kMaxShininess)
                                     : kMaxShininess);

  // Transmission
  float transmission = 0.0f;
  if (!get_float(m, AI_MATKEY_TRANSMISSION_FACTOR, transmission)) {
    aiString mode;
    float opacity = 1.0f;
    if (m.Get("$mat.gltf.alphaMode", 0, 0, mode) == AI_SUCCESS &&
        std::string(mode.C_Str()) == "BLEND" &&
        get_float(m, AI_MATKEY_OPACITY, opacity))
      transmission = 1.0f - opacity;
  }
  if (!std::isfinite(transmission)) transmission = 0.0f;
  mat.kt = MaterialParam::value(std::clamp(transmission, 0.0f, 1.0f));
  float ior = 1.5f;
  get_float(m, AI_MATKEY_REFRACTI, ior);
  mat.ior = MaterialParam::value(ior > 0.0f && std::isfinite(ior) ? ior : 1.5f);
  return mat;
}

}  // namespace

std::vector<uint32_t> append_model_materials(const std::string& model_path, const aiScene& ai,
                                             const std::vector<uint32_t>& assimp_material,
                                             Scene& scene) {
  const std::string file_name = fs::path(model_path).filename().string();
  std::map<uint32_t, uint32_t> scene_index;  // Assimp index -> scene.materials index
  for (uint32_t a : assimp_material) scene_index[a] = 0;
  for (auto& [a, index] : scene_index) {
    ZK_ASSERT(a < ai.mNumMaterials, "Assimp material index in range");
    const aiMaterial& m = *ai.mMaterials[a];
    Material mat = is_gltf(model_path) ? from_gltf(model_path, ai, m, scene)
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
  return object;
}

}  // namespace zrak
