// The thesis's OBJ scene convention. The rules, exactly (docs/scene-format.md repeats them):
//
// Objects. An object is what Assimp 5.2 makes of an `o NAME` or `g NAME` line: the faces that
// follow it, up to the next `o`/`g` line, with whatever `usemtl` materials they use. Its name
// is Assimp's node name: for `o` the first word after it, for `g` the rest of the line (so
// `g lamp PointLight` is "lamp PointLight"); faces before any `o`/`g` line are the object
// "defaultobject". Two objects may share a name; each is handled on its own. The file is read
// without PreTransformVertices (which merges parts by material and loses the names); node
// transforms, identity in OBJ, are applied anyway, so any other file Assimp reads (glTF, …)
// works the same with its node names. Suffixes are matched case-sensitively at the very end
// of the name:
//
//   NAME ends in   becomes
//   OBJ3D          a drawn MeshObject named NAME without the suffix, triangles in world space,
//                  each with its `usemtl` material (mapped as model.cpp says; named
//                  "<file>:<material>"; only materials of drawn objects are appended).
//   PointLight     a point light at the centre of the object's bounding box.
//   AreaLight      a rectangle light from the object's largest triangle (by area): at its
//                  most nearly right-angled corner P with edges e1 = A - P, e2 = B - P in the
//                  triangle's winding order (P, A, B), edge_u = e1, edge_v = e2, position
//                  = P + (e1 + e2) / 2. For a rectangle split along a diagonal that is the
//                  rectangle itself; cross(edge_u, edge_v) is the face's normal by the OBJ's
//                  counter-clockwise winding. A face that is not rectangular (|cos| of that
//                  corner > 1e-3) gives the parallelogram, with a warning.
//   SphereLight    a sphere light: centre of the bounding box, radius half its largest extent.
//   CircleLight    a disk light: centre = the area-weighted centroid of its triangles; normal =
//                  their area-weighted mean normal (winding order); radius = the largest
//                  distance of a vertex from the centre, measured in the disk's plane.
//   BBox           a SubSceneBox named NAME without the suffix, with the object's bounds, and
//                  the box of a sub-scene (below). Never drawn.
//   (anything else) ignored, with one warning listing the names.
//
// Sub-scenes (the thesis's moving parts). A drawn (OBJ3D) object belongs to a box when all its
// vertices lie inside the box, each coordinate within box.min - tol … box.max + tol, where
// tol = 1e-4 × the box's diagonal (so a vertex written on the box's face counts as inside).
// An object inside several boxes belongs to the one with the smallest volume (then the
// smallest diagonal, then the first in the file): with nested boxes the innermost wins, and
// boxes never nest as instances — every box is placed directly in the world. An object only
// partly inside a box belongs to none. Each box with at least one object becomes
//   - a SubScene named NAME (the box's name without the suffix) holding its objects as
//     MeshObjects, in file order, their vertices moved into box space: p - centre, with
//     centre = the box's bounds' centre (world_from_object identity; normals unchanged);
//   - an Instance named NAME placing it: world_from_object = translate(centre), material -1.
// Sub-scenes and instances are in the order of the boxes in the file. A box holding no object
// gets neither (a warning names it); it stays in sub_scene_boxes, which lists every box.
// Objects in no box stay static (Scene::meshes, world space). Lights and boxes are never part
// of a sub-scene, wherever they are. Materials are handled as for static objects.
//
// Light colour: the emission Ke of the material of the object's first part (its first `usemtl`)
// when any component is > 0, else that material's Kd (so Kd is the intensity, as the thesis
// wrote light colours). Area lights have samples = 0: they take RenderSettings::area_light_samples.
// An empty light (no triangles, zero area, zero radius) is an InputError naming the object.
//
// Camera: an OBJ has none. The default looks down -z at the centre of the drawn objects'
// bounds (all objects' when nothing is drawn), from a distance at which the bounding sphere
// (radius half the box's diagonal) fills the vertical field of view (45°): d = r / sin(22.5°).
#include "host/scene/obj_convention.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>

#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/log.h"
#include "host/scene/assimp_import.h"
#include "host/scene/model_materials.h"

namespace zrak {
namespace {

namespace fs = std::filesystem;

enum class Kind { kDrawn, kPointLight, kAreaLight, kSphereLight, kCircleLight, kBox, kNone };

struct Suffix {
  const char* text;
  Kind kind;
};
constexpr Suffix kSuffixes[] = {
    {"OBJ3D", Kind::kDrawn},           {"PointLight", Kind::kPointLight},
    {"AreaLight", Kind::kAreaLight},   {"SphereLight", Kind::kSphereLight},
    {"CircleLight", Kind::kCircleLight}, {"BBox", Kind::kBox},
};

// Not cos of the corner: a face this far from square is not a rectangle.
constexpr double kRectangleCosTolerance = 1e-3;

Kind kind_of(const std::string& name, std::string* base = nullptr) {
  for (const Suffix& s : kSuffixes) {
    const std::string suffix = s.text;
    if (name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      if (base) *base = name.substr(0, name.size() - suffix.size());
      return s.kind;
    }
  }
  return Kind::kNone;
}

struct Object {
  std::string name;
  std::vector<assimp_import::Part> parts;
};

void collect(const aiNode& node, const aiMatrix4x4& parent, std::vector<Object>& out) {
  const aiMatrix4x4 world = parent * node.mTransformation;
  if (node.mNumMeshes > 0) {
    Object o{node.mName.C_Str(), {}};
    for (unsigned i = 0; i < node.mNumMeshes; ++i) o.parts.push_back({node.mMeshes[i], world});
    out.push_back(std::move(o));
  }
  for (unsigned i = 0; i < node.mNumChildren; ++i) collect(*node.mChildren[i], world, out);
}

Vec3 light_color(const aiScene& ai, const Object& o) {
  const aiMaterial& m = *ai.mMaterials[ai.mMeshes[o.parts.front().mesh]->mMaterialIndex];
  aiColor3D ke(0, 0, 0), kd(0, 0, 0);
  m.Get(AI_MATKEY_COLOR_EMISSIVE, ke);
  m.Get(AI_MATKEY_COLOR_DIFFUSE, kd);
  if (ke.r > 0 || ke.g > 0 || ke.b > 0) return Vec3(ke.r, ke.g, ke.b);
  return Vec3(kd.r, kd.g, kd.b);
}

DVec3 vertex(const Mesh& mesh, size_t t, int k) { return DVec3(mesh.vertex(t, k)); }

Light rectangle_light(const std::string& path, const std::string& name, const Mesh& mesh) {
  // Largest triangle
  size_t best = 0;
  double best_area2 = -1.0;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const DVec3 a = vertex(mesh, t, 0);
    const DVec3 n = glm::cross(vertex(mesh, t, 1) - a, vertex(mesh, t, 2) - a);
    if (glm::dot(n, n) > best_area2) best_area2 = glm::dot(n, n), best = t;
  }
  if (!(best_area2 > 0.0)) throw InputError(path, "area light '" + name + "' has no area");

  // Its most nearly right-angled corner, edges in winding order
  int corner = 0;
  double best_cos = 2.0;
  for (int k = 0; k < 3; ++k) {
    const DVec3 e1 = vertex(mesh, best, (k + 1) % 3) - vertex(mesh, best, k);
    const DVec3 e2 = vertex(mesh, best, (k + 2) % 3) - vertex(mesh, best, k);
    const double c = std::abs(glm::dot(e1, e2)) / (glm::length(e1) * glm::length(e2));
    if (c < best_cos) best_cos = c, corner = k;
  }
  if (best_cos > kRectangleCosTolerance)
    log_warn(path + ": area light '" + name +
             "': its largest face is not a rectangle; using the parallelogram on two of its edges");
  const DVec3 p = vertex(mesh, best, corner);
  const DVec3 e1 = vertex(mesh, best, (corner + 1) % 3) - p;
  const DVec3 e2 = vertex(mesh, best, (corner + 2) % 3) - p;
  Light light;
  light.type = LightType::kRectangle;
  light.edge_u = Vec3(e1);
  light.edge_v = Vec3(e2);
  light.position = Vec3(p + 0.5 * (e1 + e2));
  light.normal = Vec3(glm::normalize(glm::cross(e1, e2)));
  return light;
}

Light disk_light(const std::string& path, const std::string& name, const Mesh& mesh) {
  // Area-weighted centroid and normal
  DVec3 centroid(0.0), normal_sum(0.0);
  double area_sum = 0.0;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const DVec3 a = vertex(mesh, t, 0), b = vertex(mesh, t, 1), c = vertex(mesh, t, 2);
    const DVec3 n = glm::cross(b - a, c - a);  // twice the area
    const double area = 0.5 * glm::length(n);
    centroid += area * (a + b + c) / 3.0;
    area_sum += area;
    normal_sum += n;
  }
  if (!(area_sum > 0.0) || !(glm::dot(normal_sum, normal_sum) > 0.0))
    throw InputError(path, "circle light '" + name + "' has no area (or its faces cancel)");
  centroid /= area_sum;
  const DVec3 normal = glm::normalize(normal_sum);

  // Radius in the disk's plane
  double radius = 0.0;
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      DVec3 d = vertex(mesh, t, k) - centroid;
      d -= glm::dot(d, normal) * normal;
      radius = std::max(radius, glm::length(d));
    }
  Light light;
  light.type = LightType::kDisk;
  light.position = Vec3(centroid);
  light.normal = Vec3(normal);
  light.radius = static_cast<float>(radius);
  return light;
}

// All of `object` inside `box`, within 1e-4 of the box's diagonal.
bool box_holds(const Bounds3& box, const Bounds3& object) {
  const float tol = 1e-4f * glm::length(box.extent());
  return glm::all(glm::greaterThanEqual(object.min, box.min - tol)) &&
         glm::all(glm::lessThanEqual(object.max, box.max + tol));
}

// Smaller volume, then smaller diagonal; equal boxes are not smaller (the first one stays).
bool smaller_box(const Bounds3& a, const Bounds3& b) {
  const Vec3 ea = a.extent(), eb = b.extent();
  const double va = double(ea.x) * ea.y * ea.z, vb = double(eb.x) * eb.y * eb.z;
  if (va != vb) return va < vb;
  return glm::length(ea) < glm::length(eb);
}

}  // namespace

bool uses_obj_convention(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".obj") return false;
  require_within_read_root(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open file");

  // Names as Assimp reads them: `o` takes the first word, `g` the rest of the line.
  std::string line;
  while (std::getline(in, line)) {
    size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos || (line[i] != 'o' && line[i] != 'g') || i + 1 >= line.size() ||
        (line[i + 1] != ' ' && line[i + 1] != '\t'))
      continue;
    const bool group = line[i] == 'g';
    const size_t start = line.find_first_not_of(" \t", i + 1);
    if (start == std::string::npos) continue;
    const size_t end =
        group ? line.find_last_not_of(" \t\r") + 1 : line.find_first_of(" \t\r", start);
    const std::string name =
        line.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (kind_of(name) != Kind::kNone) return true;
  }
  return false;
}

Scene load_obj_convention(const std::string& path, bool strict) {
  Scene scene;
  scene.strict = strict;
  scene.source = path;
  const assimp_import::File file = assimp_import::read(path, /*pretransform=*/false);
  const aiScene& ai = *file.scene;
  std::vector<Object> objects;
  collect(*ai.mRootNode, aiMatrix4x4(), objects);

  // Each object by its suffix
  std::vector<MeshObject> drawn;
  std::vector<Bounds3> drawn_box;  // per drawn object: its bounds
  std::vector<std::vector<uint32_t>> drawn_materials;  // Assimp indices per triangle
  std::vector<std::string> ignored;
  Bounds3 drawn_bounds, all_bounds;
  for (const Object& o : objects) {
    std::string base;
    const Kind kind = kind_of(o.name, &base);
    if (kind == Kind::kNone) {
      ignored.push_back(o.name.empty() ? "(unnamed)" : o.name);
      continue;
    }
    std::vector<uint32_t> materials;
    Mesh mesh;
    try {
      mesh = assimp_import::merge_parts(path, ai, o.parts, &materials);
    } catch (const InputError&) {
      throw InputError(path, "object '" + o.name + "' contains no triangles");
    }
    mesh.source = path + " (object " + o.name + ")";  // names the object in validation errors
    validate_mesh(mesh);
    mesh.source = path;
    const Bounds3 bounds = mesh.bounds();
    all_bounds.extend(bounds);

    Light light;
    light.name = o.name;
    light.color = light_color(ai, o);
    switch (kind) {
      case Kind::kDrawn: {
        assimp_import::require_hittable(mesh);
        drawn_bounds.extend(bounds);
        drawn_box.push_back(bounds);
        MeshObject m;
        m.name = base;
        m.mesh = std::move(mesh);
        drawn.push_back(std::move(m));
        drawn_materials.push_back(std::move(materials));
        continue;
      }
      case Kind::kBox:
        scene.sub_scene_boxes.push_back({base, bounds});
        continue;
      case Kind::kPointLight:
        light.type = LightType::kPoint;
        light.position = bounds.center();
        break;
      case Kind::kAreaLight: {
        const Light shape = rectangle_light(path, o.name, mesh);
        light.type = shape.type;
        light.position = shape.position;
        light.edge_u = shape.edge_u;
        light.edge_v = shape.edge_v;
        light.normal = shape.normal;
        break;
      }
      case Kind::kSphereLight: {
        const Vec3 e = bounds.extent();
        light.type = LightType::kSphere;
        light.position = bounds.center();
        light.radius = 0.5f * std::max({e.x, e.y, e.z});
        if (!(light.radius > 0.0f))
          throw InputError(path, "sphere light '" + o.name + "' has radius 0");
        break;
      }
      case Kind::kCircleLight: {
        const Light shape = disk_light(path, o.name, mesh);
        light.type = shape.type;
        light.position = shape.position;
        light.normal = shape.normal;
        light.radius = shape.radius;
        if (!(light.radius > 0.0f))
          throw InputError(path, "circle light '" + o.name + "' has radius 0");
        break;
      }
      case Kind::kNone: break;
    }
    if (light.type != LightType::kPoint) light.samples = 0;  // follows RenderSettings::area_light_samples
    scene.lights.push_back(light);
  }
  if (!ignored.empty()) {
    std::string list;
    for (const std::string& n : ignored) list += (list.empty() ? "" : ", ") + n;
    log_warn(path + ": ignored " + std::to_string(ignored.size()) +
             " object(s) without an OBJ3D/PointLight/AreaLight/SphereLight/CircleLight/BBox"
             " suffix: " + list);
  }

  // Which box each drawn object belongs to (-1: none)
  const auto& boxes = scene.sub_scene_boxes;
  std::vector<int> owner(drawn.size(), -1);
  for (size_t d = 0; d < drawn.size(); ++d) {
    for (size_t b = 0; b < boxes.size(); ++b) {
      if (!box_holds(boxes[b].bounds, drawn_box[d])) continue;
      if (owner[d] < 0 || smaller_box(boxes[b].bounds, boxes[static_cast<size_t>(owner[d])].bounds))
        owner[d] = static_cast<int>(b);
    }
  }
  std::vector<int> sub_scene_of_box(boxes.size(), -1);
  std::vector<std::string> empty_boxes;
  for (size_t b = 0; b < boxes.size(); ++b) {
    if (std::find(owner.begin(), owner.end(), static_cast<int>(b)) == owner.end()) {
      empty_boxes.push_back(boxes[b].name);
      continue;
    }
    sub_scene_of_box[b] = static_cast<int>(scene.sub_scenes.size());
    SubScene sub;
    sub.name = boxes[b].name;
    scene.sub_scenes.push_back(std::move(sub));
    Instance inst;
    inst.name = boxes[b].name;
    inst.sub_scene = static_cast<uint32_t>(sub_scene_of_box[b]);
    inst.world_from_object = glm::translate(glm::mat4(1.0f), boxes[b].bounds.center());
    scene.instances.push_back(std::move(inst));
  }
  if (!empty_boxes.empty()) {
    std::string list;
    for (const std::string& n : empty_boxes) list += (list.empty() ? "" : ", ") + n;
    log_warn(path + ": " + std::to_string(empty_boxes.size()) +
             " BBox object(s) hold no whole OBJ3D object and make no sub-scene: " + list);
  }

  // Materials of the drawn objects, appended once; each object to the static scene or its box
  std::vector<uint32_t> all;
  for (const auto& m : drawn_materials) all.insert(all.end(), m.begin(), m.end());
  const std::vector<uint32_t> mapped = append_model_materials(path, ai, all, scene);
  size_t next = 0;
  for (size_t d = 0; d < drawn.size(); ++d) {
    MeshObject& m = drawn[d];
    const auto first = mapped.begin() + long(next);
    m.triangle_material.assign(first, first + long(m.mesh.triangle_count()));
    next += m.mesh.triangle_count();
    if (owner[d] < 0) {
      scene.meshes.push_back(std::move(m));
      continue;
    }
    const size_t b = static_cast<size_t>(owner[d]);
    const Vec3 centre = boxes[b].bounds.center();
    for (Vec3& p : m.mesh.positions) p -= centre;
    scene.sub_scenes[static_cast<size_t>(sub_scene_of_box[b])].meshes.push_back(std::move(m));
  }

  // Default camera framing the drawn objects
  const Bounds3 frame = drawn_bounds.empty() ? all_bounds : drawn_bounds;
  if (!frame.empty()) scene.camera = camera_framing(frame, Vec3(0.0f, 0.0f, -1.0f), scene.camera.fov_y_degrees);
  return scene;
}

}  // namespace zrak
