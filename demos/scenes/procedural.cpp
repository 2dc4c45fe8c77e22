#include "demos/scenes/procedural.h"

#include <cmath>
#include <filesystem>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "host/accel/instances.h"
#include "host/core/check.h"
#include "host/scene/texture.h"

#ifndef ZRAK_SOURCE_DIR
#define ZRAK_SOURCE_DIR "."
#endif

namespace zrak::demo {

std::string asset_path(const std::string& relative) {
  namespace fs = std::filesystem;
  if (fs::exists(relative)) return relative;
  const fs::path in_tree = fs::path(ZRAK_SOURCE_DIR) / relative;
  if (fs::exists(in_tree)) return in_tree.string();
  return relative;  // the loader's error names it
}

void smooth_normals(Mesh& mesh) {
  mesh.normals.assign(mesh.positions.size(), Vec3(0.0f));
  for (const glm::uvec3& t : mesh.triangles) {
    const Vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    const Vec3 n = glm::cross(b - a, c - a);  // length = twice the area: area weighting
    for (int k = 0; k < 3; ++k) mesh.normals[t[k]] += n;
  }
  for (Vec3& n : mesh.normals) {
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : Vec3(0.0f, 1.0f, 0.0f);
  }
}

Mesh heightfield(int n, float size, const std::function<float(float, float)>& height) {
  ZK_ASSERT(n >= 1, "a heightfield has at least one quad");
  Mesh mesh;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float u = float(i) / n, v = float(j) / n;
      const float x = (u - 0.5f) * size, z = (0.5f - v) * size;
      mesh.positions.emplace_back(x, height(x, z), z);
      mesh.uvs.emplace_back(u, v);
    }
  add_grid_triangles(mesh, n, n);  // counter-clockwise seen from above (+y): v grows towards −z
  smooth_normals(mesh);
  return mesh;
}

void add_grid_triangles(Mesh& mesh, int rows, int columns, bool flip) {
  const uint32_t row = static_cast<uint32_t>(columns) + 1;
  for (uint32_t j = 0; j < static_cast<uint32_t>(rows); ++j)
    for (uint32_t i = 0; i < static_cast<uint32_t>(columns); ++i) {
      const uint32_t a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      mesh.triangles.push_back(flip ? glm::uvec3(a, d, b) : glm::uvec3(a, b, d));
      mesh.triangles.push_back(flip ? glm::uvec3(a, c, d) : glm::uvec3(a, d, c));
    }
}

Mesh helix_tube(float radius, float height, float turns, float tube_radius, int segments, int sides) {
  Mesh mesh;
  const float two_pi = glm::two_pi<float>();
  auto centre = [&](float s) {  // s in [0, 1]
    const float a = s * turns * two_pi;
    return Vec3(radius * std::cos(a), s * height, radius * std::sin(a));
  };
  for (int i = 0; i <= segments; ++i) {
    const float s = float(i) / segments;
    const float ds = 1e-3f;
    const Vec3 tangent = glm::normalize(centre(std::min(s + ds, 1.0f)) - centre(std::max(s - ds, 0.0f)));
    // Frame: the radial direction (towards the axis' outside), made orthogonal to the tangent.
    const float a = s * turns * two_pi;
    Vec3 radial(std::cos(a), 0.0f, std::sin(a));
    radial = glm::normalize(radial - glm::dot(radial, tangent) * tangent);
    const Vec3 binormal = glm::cross(tangent, radial);
    const Vec3 c = centre(s);
    for (int k = 0; k <= sides; ++k) {
      const float phi = two_pi * float(k) / sides;
      const Vec3 dir = std::cos(phi) * radial + std::sin(phi) * binormal;
      mesh.positions.push_back(c + tube_radius * dir);
      mesh.uvs.emplace_back(s * turns, float(k) / sides);
    }
  }
  add_grid_triangles(mesh, segments, sides, true);
  smooth_normals(mesh);
  // The outward normal is known exactly; orient the triangles' winding consistently with it.
  for (glm::uvec3& t : mesh.triangles) {
    const Vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    if (glm::dot(glm::cross(b - a, c - a), mesh.normals[t[0]]) < 0.0f) std::swap(t[1], t[2]);
  }
  smooth_normals(mesh);
  return mesh;
}

Mesh box(const Vec3& h) {
  Mesh mesh;
  // Per face: normal, and two in-plane axes u, v with u × v = normal.
  const Vec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const Vec3& n : normals) {
    const Vec3 u = std::fabs(n.y) > 0.5f ? Vec3(1, 0, 0) : glm::normalize(glm::cross(Vec3(0, 1, 0), n));
    const Vec3 v = glm::cross(n, u);
    const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
    const float cu[4] = {-1, 1, 1, -1}, cv[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
      mesh.positions.push_back((n + cu[k] * u + cv[k] * v) * h);
      mesh.normals.push_back(n);
      mesh.uvs.emplace_back(0.5f * (cu[k] + 1.0f), 0.5f * (cv[k] + 1.0f));
    }
    mesh.triangles.emplace_back(base, base + 1, base + 2);
    mesh.triangles.emplace_back(base, base + 2, base + 3);
  }
  return mesh;
}

Texture procedural_texture(const std::string& label, int width, int height, int channels,
                           const std::function<Vec3(float, float)>& texel) {
  std::vector<float> rgb(size_t(width) * height * 3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      // Row y counts from the top; v = 0 is the bottom row.
      const Vec3 c = texel((x + 0.5f) / width, 1.0f - (y + 0.5f) / height);
      float* p = &rgb[(size_t(y) * width + x) * 3];
      p[0] = c.x, p[1] = c.y, p[2] = c.z;
    }
  return make_texture(label, width, height, rgb, channels);
}

namespace {
float lattice(int x, int y, uint32_t seed) {
  uint32_t h = static_cast<uint32_t>(x) * 0x8da6b343u ^ static_cast<uint32_t>(y) * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  h *= 0x297a2d39u;
  h ^= h >> 15;
  return (h & 0xffffffu) / float(0xffffff);
}
float smooth(float t) { return t * t * (3.0f - 2.0f * t); }
}  // namespace

float value_noise(float x, float y, uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  const float tx = smooth(x - fx), ty = smooth(y - fy);
  const float a = lattice(ix, iy, seed), b = lattice(ix + 1, iy, seed);
  const float c = lattice(ix, iy + 1, seed), d = lattice(ix + 1, iy + 1, seed);
  return glm::mix(glm::mix(a, b, tx), glm::mix(c, d, tx), ty);
}

float fbm(float x, float y, int octaves, uint32_t seed) {
  float sum = 0.0f, amplitude = 0.5f, norm = 0.0f;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * value_noise(x, y, seed + o);
    norm += amplitude;
    amplitude *= 0.5f;
    x *= 2.0f;
    y *= 2.0f;
  }
  return sum / norm;
}

uint32_t add_material(Scene& scene, Material m) {
  scene.materials.push_back(std::move(m));
  return static_cast<uint32_t>(scene.materials.size() - 1);
}

int add_texture(Scene& scene, Texture t) {
  scene.textures.push_back(std::move(t));
  return static_cast<int>(scene.textures.size() - 1);
}

uint32_t add_sub_scene(Scene& scene, SubScene s) {
  scene.sub_scenes.push_back(std::move(s));
  return static_cast<uint32_t>(scene.sub_scenes.size() - 1);
}

Light panel_light(const std::string& name, const Vec3& color, const Vec3& position, float side) {
  Light light;
  light.name = name;
  light.type = LightType::kPoint;
  light.color = color;
  light.position = position;
  light.edge_u = Vec3(side, 0.0f, 0.0f);
  light.edge_v = Vec3(0.0f, 0.0f, side);
  light.samples = 0;  // as an area light: RenderSettings::area_light_samples
  return light;
}

Material glass_material(float ks, const Vec3& absorption) {
  Material glass;
  glass.name = "glass";
  glass.color = MaterialParam::rgb(Vec3(1.0f));
  glass.kd = MaterialParam::value(0.03f);
  glass.ks = MaterialParam::value(ks);
  glass.shininess = MaterialParam::value(200.0f);
  glass.kr = MaterialParam::value(0.08f);
  glass.kt = MaterialParam::value(0.9f);
  glass.ior = MaterialParam::value(1.5f);
  glass.absorption = MaterialParam::rgb(absorption);
  return glass;
}

uint32_t add_sphere_sub_scene(Scene& scene, const std::string& name, float radius, uint32_t material) {
  SubScene sub;
  sub.name = name;
  Sphere sphere;
  sphere.name = name;
  sphere.radius = radius;
  sphere.material = material;
  sub.spheres.push_back(sphere);
  return add_sub_scene(scene, std::move(sub));
}

size_t add_instance(Scene& scene, const std::string& name, uint32_t sub_scene, const glm::mat4& world_from_object,
                    int material) {
  Instance in;
  in.name = name;
  in.sub_scene = sub_scene;
  in.world_from_object = world_from_object;
  in.material = material;
  scene.instances.push_back(in);
  return scene.instances.size() - 1;
}

MeshObject mesh_object(const std::string& name, Mesh mesh, uint32_t material, const glm::mat4& world_from_object) {
  MeshObject m;
  m.name = name;
  m.triangle_material.assign(mesh.triangle_count(), material);
  m.mesh = std::move(mesh);
  m.world_from_object = world_from_object;
  return m;
}

std::vector<MeshObject> merge_meshes(Scene& dst, Scene&& src, std::vector<Sphere>* spheres,
                                     std::vector<uint32_t>* material_map) {
  const int texture_offset = static_cast<int>(dst.textures.size());
  for (Texture& t : src.textures) dst.textures.push_back(std::move(t));
  std::vector<uint32_t> map(src.materials.size(), 0);
  for (size_t i = 1; i < src.materials.size(); ++i) {
    Material m = src.materials[i];
    for (MaterialParam* p : {&m.color, &m.kd, &m.ks, &m.shininess, &m.kr, &m.gloss, &m.kt, &m.ior, &m.absorption})
      if (p->texture >= 0) p->texture += texture_offset;
    map[i] = add_material(dst, std::move(m));
  }
  std::vector<MeshObject> meshes = std::move(src.meshes);
  for (MeshObject& m : meshes)
    for (uint32_t& id : m.triangle_material) id = map.at(id);
  if (spheres) {
    for (Sphere s : src.spheres) {
      s.material = map.at(s.material);
      spheres->push_back(s);
    }
  }
  if (material_map) *material_map = map;
  return meshes;
}

Bounds3 mesh_bounds(const std::vector<MeshObject>& meshes, const glm::mat4& m) {
  Bounds3 b;
  for (const MeshObject& mo : meshes) b.extend(transform_bounds(mo.mesh.bounds(), m * mo.world_from_object));
  return b;
}

SceneCounts count_scene(const Scene& scene) {
  SceneCounts c;
  for (const MeshObject& m : scene.meshes) c.triangles += m.mesh.triangle_count();
  c.spheres = scene.spheres.size();
  c.unique_triangles = c.triangles;
  for (const SubScene& s : scene.sub_scenes)
    for (const MeshObject& m : s.meshes) c.unique_triangles += m.mesh.triangle_count();
  for (const Instance& in : scene.instances) {
    const SubScene& s = scene.sub_scenes.at(in.sub_scene);
    for (const MeshObject& m : s.meshes) c.triangles += m.mesh.triangle_count();
    c.spheres += s.spheres.size();
  }
  c.instances = scene.instances.size();
  c.sub_scenes = scene.sub_scenes.size();
  return c;
}

size_t find_instance(const Scene& scene, const std::string& name) {
  for (size_t i = 0; i < scene.instances.size(); ++i)
    if (scene.instances[i].name == name) return i;
  throw Error("no instance named '" + name + "'");
}

glm::mat4 translate(const Vec3& t) { return glm::translate(glm::mat4(1.0f), t); }
glm::mat4 rotate_y(float radians) { return glm::rotate(glm::mat4(1.0f), radians, Vec3(0.0f, 1.0f, 0.0f)); }
glm::mat4 scale(float s) { return glm::scale(glm::mat4(1.0f), Vec3(s)); }

Camera look_at(const Vec3& eye, const Vec3& target, float fov_y_degrees) {
  Camera c;
  c.position = eye;
  c.forward = glm::normalize(target - eye);
  const Vec3 right = glm::normalize(glm::cross(c.forward, Vec3(0.0f, 1.0f, 0.0f)));
  c.up = glm::cross(right, c.forward);
  c.fov_y_degrees = fov_y_degrees;
  return c;
}

}  // namespace zrak::demo
