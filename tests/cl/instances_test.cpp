// Two-level traversal (sub-scenes placed by instances) against references computed without
// it: the renderer's image of an instanced scene against the same scene flattened (every
// instance baked into the static geometry), and RayTracer's hits against brute force over
// every instance's primitives transformed to world space in double precision.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "host/accel/instances.h"
#include "host/core/check.h"
#include "host/render/ray_tracer.h"
#include "host/render/renderer.h"
#include "host/scene/mesh.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/render_scenes.h"
#include "tests/support/test_meshes.h"

using namespace zrak;
using namespace zrak::test;

namespace {

using DMat4 = glm::dmat4;

glm::mat4 translate(const Vec3& t) { return glm::translate(glm::mat4(1.0f), t); }
glm::mat4 rotate(float degrees, const Vec3& axis) {
  return glm::rotate(glm::mat4(1.0f), glm::radians(degrees), glm::normalize(axis));
}
glm::mat4 scale(const Vec3& s) { return glm::scale(glm::mat4(1.0f), s); }

// A torus around +y (major radius R, minor r), outward counter-clockwise, per-vertex normals.
MeshObject torus(float R, float r, int nu, int nv, uint32_t material) {
  MeshObject o;
  o.name = "torus";
  const float pi2 = 6.28318530718f;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const float u = pi2 * i / nu, v = pi2 * j / nv;
      o.mesh.positions.push_back({(R + r * std::cos(v)) * std::cos(u), r * std::sin(v), (R + r * std::cos(v)) * std::sin(u)});
      o.mesh.normals.push_back({std::cos(v) * std::cos(u), std::sin(v), std::cos(v) * std::sin(u)});
    }
  auto at = [&](int i, int j) { return static_cast<uint32_t>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      o.mesh.triangles.push_back({a, d, c});
      o.mesh.triangles.push_back({a, c, b});
    }
  o.triangle_material.assign(o.mesh.triangles.size(), material);
  return o;
}

// The box |x|, |y|, |z| <= h, outward counter-clockwise faces, no vertex normals.
MeshObject box(float h, uint32_t material) {
  MeshObject o;
  o.name = "box";
  for (int c = 0; c < 8; ++c) o.mesh.positions.push_back({c & 1 ? h : -h, c & 2 ? h : -h, c & 4 ? h : -h});
  const uint32_t faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    o.mesh.triangles.push_back({f[0], f[1], f[2]});
    o.mesh.triangles.push_back({f[0], f[2], f[3]});
  }
  o.triangle_material.assign(o.mesh.triangles.size(), material);
  return o;
}

// The instanced scene with every instance baked into the static geometry: meshes placed by
// instance × mesh transform, spheres moved and scaled (uniform scale only), overrides applied.
Scene flattened(const Scene& scene) {
  Scene flat = scene;
  flat.sub_scenes.clear();
  flat.instances.clear();
  for (const Instance& inst : scene.instances) {
    const SubScene& sub = scene.sub_scenes.at(inst.sub_scene);
    for (MeshObject m : sub.meshes) {
      m.world_from_object = inst.world_from_object * m.world_from_object;
      if (inst.material >= 0) m.triangle_material.assign(m.mesh.triangles.size(), static_cast<uint32_t>(inst.material));
      flat.meshes.push_back(m);
    }
    const glm::mat3 linear(inst.world_from_object);
    const float s = std::cbrt(std::fabs(glm::determinant(linear)));
    for (Sphere sp : sub.spheres) {
      // Uniform scale only: the columns have one length.
      for (int c = 0; c < 3; ++c) REQUIRE(glm::length(linear[c]) == Approx(s).epsilon(1e-5));
      sp.center = Vec3(inst.world_from_object * Vec4(sp.center, 1.0f));
      sp.radius *= s;
      if (inst.material >= 0) sp.material = static_cast<uint32_t>(inst.material);
      flat.spheres.push_back(sp);
    }
  }
  return flat;
}

// --- Brute force over world-space primitives (double) -------------------------------------

struct WorldPrim {
  bool sphere = false;
  DVec3 a, b, c;       // triangle in world space
  DMat4 object_from_world;  // sphere: the ray goes to object space, the sphere stays round there
  DVec3 center;
  double radius = 0.0;
};

struct WorldScene {
  std::vector<WorldPrim> prims;  // by global hit id (id_base + local id)
  struct Box {
    DVec3 lo, hi;
    uint32_t first, count;
  };
  std::vector<Box> boxes;  // per instance, padded: a ray missing it misses its primitives
};

WorldScene world_scene(const std::vector<SubSceneAccel>& subs, const std::vector<Mesh>& meshes,
                       const std::vector<std::vector<Sphere3>>& spheres, const std::vector<InstancePlacement>& placed,
                       const std::vector<DevInstance>& records) {
  WorldScene w;
  for (size_t i = 0; i < placed.size(); ++i) {
    const DMat4 m(placed[i].world_from_object);
    const DMat4 inv = glm::inverse(m);
    const Mesh& mesh = meshes[placed[i].sub_scene];
    REQUIRE(records[i].id_base == w.prims.size());
    WorldScene::Box box{DVec3(INFINITY), DVec3(-INFINITY), static_cast<uint32_t>(w.prims.size()), 0};
    auto grow = [&](const DVec3& p) { box.lo = glm::min(box.lo, p), box.hi = glm::max(box.hi, p); };
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      WorldPrim p;
      p.a = DVec3(m * glm::dvec4(DVec3(mesh.vertex(t, 0)), 1.0));
      p.b = DVec3(m * glm::dvec4(DVec3(mesh.vertex(t, 1)), 1.0));
      p.c = DVec3(m * glm::dvec4(DVec3(mesh.vertex(t, 2)), 1.0));
      grow(p.a), grow(p.b), grow(p.c);
      w.prims.push_back(p);
    }
    for (const Sphere3& s : spheres[placed[i].sub_scene]) {
      WorldPrim p;
      p.sphere = true;
      p.object_from_world = inv;
      p.center = DVec3(s.center);
      p.radius = s.radius;
      for (int c = 0; c < 8; ++c) {
        const DVec3 corner = p.center + p.radius * DVec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
        grow(DVec3(m * glm::dvec4(corner, 1.0)));
      }
      w.prims.push_back(p);
    }
    box.count = static_cast<uint32_t>(w.prims.size()) - box.first;
    REQUIRE(box.count == subs[placed[i].sub_scene].primitive_count());
    const DVec3 pad = 1e-6 * (glm::abs(box.lo) + glm::abs(box.hi)) + DVec3(1e-9);
    box.lo -= pad, box.hi += pad;
    if (box.count > 0) w.boxes.push_back(box);
  }
  return w;
}

// Float rounds a transformed ray's origin by a few ulps of the coordinates it works with:
// distances across the ray (to an edge, to a sphere's outline, along a surface's normal)
// are then uncertain by about that. kTol, relative to the ray's scale (ray_scale), is that
// uncertainty with a margin of ~30: a hit that differs by more is wrong, a ray that passes
// closer than it to an edge or outline (or ends that close to tmin/tmax) may go either way.
constexpr double kTol = 1e-5;

// |origin| + |hit point - origin| + 1: the magnitude of the numbers a float traversal rounds.
double ray_scale(const DVec3& o, const DVec3& d, double t) {
  return glm::length(o) + (std::isfinite(t) ? std::fabs(t) * glm::length(d) : 0.0) + 1.0;
}

struct PrimHit {
  double t = NAN;        // in [tmin, tmax], or NaN: a miss
  double cosine = 1.0;   // |cos| between the ray and the surface normal at the hit
  bool graze = false;    // the ray passes within the rounding of an edge/outline/tmin/tmax
};

PrimHit intersect(const WorldPrim& p, const DVec3& o, const DVec3& d, double tmin, double tmax) {
  PrimHit out;
  auto near_end = [&](double t) {
    const double L = ray_scale(o, d, t);
    return std::fabs(t - tmin) * glm::length(d) <= kTol * L ||
           (std::isfinite(tmax) && std::fabs(t - tmax) * glm::length(d) <= kTol * L);
  };
  if (!p.sphere) {
    const DVec3 e1 = p.b - p.a, e2 = p.c - p.a, pv = glm::cross(d, e2);
    const DVec3 n = glm::cross(e1, e2);
    const double area2 = glm::length(n);
    if (area2 <= 1e-12 * glm::dot(e1, e1)) return out;  // degenerate: never hit
    const double det = glm::dot(e1, pv);
    if (std::fabs(det) <= 1e-9 * glm::length(d) * area2) {  // the ray lies in the plane
      out.graze = true;
      return out;
    }
    const DVec3 tv = o - p.a, qv = glm::cross(tv, e1);
    const double u = glm::dot(tv, pv) / det, v = glm::dot(d, qv) / det, t = glm::dot(e2, qv) / det;
    // Distance of the plane point from each edge's line: weight × the height onto that edge.
    const double to_edge = std::min({std::fabs(u) * area2 / glm::length(e2), std::fabs(v) * area2 / glm::length(e1),
                                     std::fabs(1.0 - u - v) * area2 / glm::length(p.c - p.b)});
    out.graze = to_edge <= kTol * ray_scale(o, d, t) || near_end(t);
    out.cosine = std::fabs(glm::dot(d, n)) / (glm::length(d) * area2);
    if (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t >= tmin && t <= tmax) out.t = t;
    return out;
  }
  // A sphere in its own space (any affine placement: an ellipsoid in the world).
  const DVec3 oo = DVec3(p.object_from_world * glm::dvec4(o, 1.0)) - p.center;
  const DVec3 od = DVec3(p.object_from_world * glm::dvec4(d, 0.0));
  const double a = glm::dot(od, od), b = glm::dot(oo, od);
  const DVec3 perp = oo - (b / a) * od;  // the centre's offset from the line
  const double dist = glm::length(perp), r = p.radius;
  const double object_scale = glm::length(oo) + r + 1e-3;
  out.graze = std::fabs(dist - r) <= kTol * object_scale;
  if (dist > r) return out;
  const double h = std::sqrt(a * (r - dist) * (r + dist));
  const double t0 = (-b - h) / a, t1 = (-b + h) / a;
  out.graze = out.graze || near_end(t0) || near_end(t1);
  const double t = t0 >= tmin && t0 <= tmax ? t0 : (t1 >= tmin && t1 <= tmax ? t1 : NAN);
  if (std::isnan(t)) return out;
  out.t = t;
  out.cosine = std::fabs(glm::dot(glm::normalize(od), (oo + t * od) / r));  // object space: a fair measure
  return out;
}

bool ray_meets_box(const DVec3& o, const DVec3& d, double tmin, double tmax, const WorldScene::Box& b) {
  double t0 = tmin, t1 = tmax;
  for (int k = 0; k < 3; ++k) {
    const double inv = 1.0 / d[k];
    double a = (b.lo[k] - o[k]) * inv, c = (b.hi[k] - o[k]) * inv;
    if (std::isnan(a) || std::isnan(c)) {  // d[k] = 0 with the origin on a face
      if (o[k] < b.lo[k] || o[k] > b.hi[k]) return false;
      continue;
    }
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a), t1 = std::min(t1, c);
  }
  return t0 <= t1;
}

struct BruteHit {
  double t = NAN;
  uint32_t id = ZK_MISS;
};

BruteHit brute_closest(const WorldScene& w, const DevRay& r) {
  const DVec3 o(r.org_tmin.x, r.org_tmin.y, r.org_tmin.z), d(r.dir_tmax.x, r.dir_tmax.y, r.dir_tmax.z);
  const double tmin = r.org_tmin.w, tmax = r.dir_tmax.w;
  BruteHit best;
  for (const WorldScene::Box& b : w.boxes) {
    if (!ray_meets_box(o, d, tmin, std::isnan(best.t) ? tmax : best.t, b)) continue;
    for (uint32_t i = b.first; i < b.first + b.count; ++i) {
      const double t = intersect(w.prims[i], o, d, tmin, tmax).t;
      if (!std::isnan(t) && (std::isnan(best.t) || t < best.t)) best = {t, i};
    }
  }
  return best;
}

struct WorldAgreement {
  size_t rays = 0, hits = 0, same = 0, ties = 0, edge_cases = 0, wrong = 0;
  size_t occluded_vs_closest = 0;  // intersect_any disagreeing with intersect_closest
  size_t occluded_vs_brute = 0;    // … with brute force, not at a graze
  size_t bad_id = 0;               // a device id that is no instanced primitive
  double max_rel_t = 0.0;         // worst relative t difference over same/tie rays
  double max_normal_error = 0.0;  // worst distance along the normal / ray_scale (<= kTol)
  std::string first_wrong;
};

WorldAgreement compare(const WorldScene& w, const std::vector<DevRay>& rays, const std::vector<BruteHit>& ref,
                       const std::vector<DevHit>& hits, const std::vector<zk_u32>& occluded) {
  WorldAgreement a;
  a.rays = rays.size();
  for (size_t i = 0; i < rays.size(); ++i) {
    const DevRay& r = rays[i];
    const DVec3 o(r.org_tmin.x, r.org_tmin.y, r.org_tmin.z), d(r.dir_tmax.x, r.dir_tmax.y, r.dir_tmax.z);
    const double tmin = r.org_tmin.w, tmax = r.dir_tmax.w;
    const BruteHit& b = ref[i];
    const DevHit& h = hits[i];
    a.hits += b.id != ZK_MISS;
    a.occluded_vs_closest += occluded[i] != (h.id != ZK_MISS ? 1u : 0u);
    if (h.id != ZK_MISS && h.id >= w.prims.size()) {
      ++a.bad_id;
      continue;
    }
    bool graze = false;
    PrimHit bh, hh;
    if (b.id != ZK_MISS) bh = intersect(w.prims[b.id], o, d, tmin, tmax), graze |= bh.graze;
    if (h.id != ZK_MISS) hh = intersect(w.prims[h.id], o, d, tmin, tmax), graze |= hh.graze;
    if (occluded[i] != (b.id != ZK_MISS ? 1u : 0u) && !graze) ++a.occluded_vs_brute;
    if (b.id == ZK_MISS && h.id == ZK_MISS) {
      ++a.same;
      continue;
    }
    if (b.id != ZK_MISS && h.id != ZK_MISS) {
      // The distance along the normal between the two hit points, against the ray's scale.
      const double L = ray_scale(o, d, b.t);
      auto off = [&](double t, double cosine) { return std::fabs(t - b.t) * glm::length(d) * std::max(cosine, 1e-3) / L; };
      const double e = off(h.t, bh.cosine);
      if (e <= kTol) {
        a.max_rel_t = std::max(a.max_rel_t, std::fabs(h.t - b.t) / b.t);
        a.max_normal_error = std::max(a.max_normal_error, e);
        if (b.id == h.id) {
          ++a.same;
          continue;
        }
        // A tie: the device's primitive really lies there too (overlapping instances, a shared edge).
        if (!std::isnan(hh.t) && off(hh.t, hh.cosine) <= kTol) {
          ++a.ties;
          continue;
        }
      }
    }
    if (graze) {
      ++a.edge_cases;
    } else {
      if (a.wrong == 0) {
        char buf[400];
        std::snprintf(buf, sizeof buf,
                      "ray %zu: o (%g %g %g) d (%g %g %g) [%g, %g]: brute id %u t %.9g, device id %u t %.9g", i, o.x,
                      o.y, o.z, d.x, d.y, d.z, tmin, tmax, b.id, b.t, h.id, h.t);
        a.first_wrong = buf;
      }
      ++a.wrong;
    }
  }
  return a;
}

// Instance k's transform at time `time`: translation on a path, rotation about its own axis,
// scale (non-uniform for triangle meshes, some mirrored), all smooth in time.
glm::mat4 moving_transform(uint32_t k, float time, bool uniform, float size) {
  std::mt19937 rng(1000 + k);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const Vec3 base(4.0f * u(rng), 4.0f * u(rng), 4.0f * u(rng));
  const Vec3 path(u(rng), u(rng), u(rng));
  const Vec3 axis = glm::normalize(Vec3(u(rng), u(rng), u(rng)) + Vec3(0.0f, 0.0f, 1e-3f));
  const float spin = 90.0f * u(rng), phase = 3.0f * u(rng);
  const Vec3 ns(1.0f + 0.4f * u(rng), 1.0f + 0.4f * u(rng), 1.0f + 0.4f * u(rng));
  const float pulse = 1.0f + 0.25f * std::sin(2.0f * time + phase);
  Vec3 s = size * pulse * (uniform ? Vec3(ns.x) : ns * Vec3(1.0f, 1.0f + 0.3f * std::sin(time), 1.0f));
  if (k % 7 == 3) s.x = -s.x;  // mirrored (a sphere stays a sphere)
  return translate(base + std::sin(time + phase) * path) * rotate(spin * time + 40.0f * phase, axis) * scale(s);
}

}  // namespace

TEST_CASE("instances: an instanced scene renders as the same scene flattened", "[cl]") {
  Scene scene;
  // 1 floor (a little reflective), 2 red plastic, 3 blue, 4 glass-ish, 5 green, 6 mirror.
  Material floor = phong_material({0.7f, 0.7f, 0.6f}, 0.9f, 0.1f, 10.0f);
  floor.kr = MaterialParam::value(0.3f);
  scene.materials.push_back(floor);
  scene.materials.push_back(phong_material({0.9f, 0.2f, 0.15f}, 0.8f, 0.5f, 40.0f));
  scene.materials.push_back(phong_material({0.2f, 0.3f, 0.9f}, 0.9f, 0.2f, 20.0f));
  Material glass = phong_material({0.9f, 0.9f, 0.7f}, 0.3f, 0.4f, 60.0f);
  glass.kt = MaterialParam::value(0.6f);
  glass.kr = MaterialParam::value(0.1f);
  glass.ior = MaterialParam::value(1.5f);
  glass.absorption = MaterialParam::rgb({0.3f, 0.1f, 0.05f});
  scene.materials.push_back(glass);
  scene.materials.push_back(phong_material({0.2f, 0.8f, 0.3f}, 0.7f, 0.6f, 50.0f));
  Material mirror = phong_material(Vec3(1.0f), 0.05f, 0.0f, 1.0f);
  mirror.kr = MaterialParam::value(0.9f);
  scene.materials.push_back(mirror);

  // Static geometry: a floor and a back wall, which also hold every instance's bounds
  // (so that the scene's bounds, and with them the ray epsilon, are the same flattened).
  scene.meshes.push_back(floor_quad(4.0f, 1));
  MeshObject wall = floor_quad(4.0f, 1);
  wall.world_from_object = translate({0.0f, 4.0f, -4.0f}) * rotate(90.0f, {1, 0, 0});  // y = 0 → z = -4, facing +z
  wall.triangle_material = {3, 3};
  scene.meshes.push_back(wall);

  // Sub-scenes: a torus with vertex normals (itself placed in its space: a nested transform),
  // a glass box, and two overlapping spheres.
  SubScene ring{"ring", {torus(0.6f, 0.22f, 14, 8, 2)}, {}};
  ring.meshes[0].world_from_object = translate({0.1f, 0.0f, -0.05f}) * rotate(20.0f, {1, 0, 1});
  SubScene crate{"crate", {box(0.35f, 4)}, {}};
  SubScene balls{"balls", {}, {{"big", "", Vec3(0.15f, 0.1f, 0.0f), 0.5f, 5}, {"small", "", Vec3(-0.3f, 0.45f, 0.25f), 0.22f, 2}}};
  scene.sub_scenes = {ring, crate, balls};

  auto place = [&](const char* name, uint32_t sub, const glm::mat4& m, int material = -1) {
    scene.instances.push_back({name, sub, m, material});
  };
  place("ring rotated", 0, translate({-1.6f, 0.9f, 0.2f}) * rotate(65.0f, {1, 0.3f, 0}));
  place("ring squashed", 0, translate({1.5f, 0.6f, -0.8f}) * rotate(-30.0f, {0, 1, 0.2f}) * scale({1.4f, 0.6f, 0.9f}));
  const glm::mat4 parent = translate({0.2f, 1.9f, -1.8f}) * rotate(35.0f, {0, 1, 0});
  const glm::mat4 child = rotate(80.0f, {1, 0, 0}) * scale({1.2f, 1.2f, 0.7f});
  place("ring nested, mirror", 0, parent * child, 6);
  place("crate mirrored", 1, translate({0.3f, 0.5f, 0.9f}) * rotate(30.0f, {0.2f, 1, 0}) * scale({-1.3f, 1.0f, 0.8f}));
  place("crate overlapping", 1, translate({0.55f, 0.75f, 0.7f}) * rotate(-50.0f, {1, 1, 0}));
  place("balls", 2, translate({-0.6f, 0.8f, 1.6f}) * rotate(120.0f, {0.3f, 1, -0.4f}) * scale(Vec3(0.8f)));
  place("balls mirrored", 2, translate({2.0f, 0.9f, 1.1f}) * rotate(-70.0f, {0, 0, 1}) * scale({-1.1f, 1.1f, 1.1f}));

  Light point;
  point.position = {2.5f, 5.0f, 3.5f};
  point.color = Vec3(0.7f);
  Light area;
  area.type = LightType::kRectangle;
  area.position = {-1.0f, 3.6f, 1.0f};
  area.edge_u = {1.5f, 0.0f, 0.0f};
  area.edge_v = {0.0f, 0.0f, 1.5f};  // edge_u × edge_v = -y: lights downwards
  area.color = Vec3(0.6f);
  scene.lights = {point, area};
  scene.camera.position = {0.0f, 3.2f, 6.5f};
  scene.camera.forward = glm::normalize(Vec3(0.0f, 1.0f, 0.0f) - scene.camera.position);
  scene.camera.up = glm::normalize(glm::cross(glm::cross(scene.camera.forward, Vec3(0, 1, 0)), scene.camera.forward));
  scene.camera.fov_y_degrees = 50.0f;
  RenderSettings s;
  s.width = s.height = 64;
  s.max_depth = 2;
  s.area_light_samples = 8;
  s.ambient = Vec3(0.05f);
  s.background = Vec3(0.1f, 0.15f, 0.2f);

  ClContext& cl = test_cl_context();
  const Scene flat = flattened(scene);
  REQUIRE(flat.meshes.size() == 2 + 5);
  REQUIRE(flat.spheres.size() == 4);
  const std::vector<float> instanced = Renderer(cl, scene).render(s);
  const std::vector<float> reference = Renderer(cl, flat).render(s);
  REQUIRE(instanced.size() == reference.size());

  // Per pixel, the largest channel difference. Transforming the ray instead of the vertices
  // rounds differently (relative 1e-6 or so): smooth shading moves by about that, while a
  // pixel whose camera or shadow ray grazes a silhouette or shadow edge may go either way.
  size_t over_1e5 = 0, over_1e3 = 0, lit = 0;
  double worst = 0.0;
  int worst_x = -1, worst_y = -1;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const Vec3 a = pixel(instanced, s.width, x, y), b = pixel(reference, s.width, x, y);
      const DVec3 dd = glm::abs(DVec3(a) - DVec3(b));
      const double diff = std::max({dd.x, dd.y, dd.z});
      lit += std::max({b.x, b.y, b.z}) > 0.2f;
      over_1e5 += diff > 1e-5;
      over_1e3 += diff > 1e-3;
      if (diff > 1e-5 && over_1e5 <= 20) {  // the first 20, reported on failure
        UNSCOPED_INFO("pixel (" << x << ", " << y << "): instanced " << a.x << " " << a.y << " " << a.z
                                << ", flattened " << b.x << " " << b.y << " " << b.z);
      }
      if (diff > worst) worst = diff, worst_x = x, worst_y = y;
    }
  const size_t pixels = static_cast<size_t>(s.width) * s.height;
  CAPTURE(pixels, lit, over_1e5, over_1e3, worst, worst_x, worst_y);
  CHECK(lit > pixels / 4);              // the picture is not mostly background
  CHECK(over_1e5 <= pixels / 256);  // ≥ 99.6 % within 1e-5 (4 of 4096 here, none above 2.1e-5)
  CHECK(over_1e3 <= 4);             // a grazing camera or shadow ray flipped: a few edge pixels at most
}

TEST_CASE("instances: the top level stays correct while instances move", "[cl]") {
  ClContext& cl = test_cl_context();
  // Sub-scenes: the teapot, a triangle soup, spheres, soup and spheres together, and one
  // with nothing in it (an instance with empty bounds).
  std::vector<Mesh> meshes;
  std::vector<std::vector<Sphere3>> spheres;
  meshes.push_back(load_mesh(data_path("teapot/teapot.obj")));
  spheres.push_back({});
  meshes.push_back(random_soup(300, 21));
  spheres.push_back({});
  meshes.push_back(Mesh{});
  spheres.push_back(random_spheres(25, 22));
  meshes.push_back(random_soup(60, 23));
  spheres.push_back(random_spheres(8, 24));
  meshes.push_back(Mesh{});
  spheres.push_back({});
  std::vector<SubSceneAccel> subs;
  std::vector<float> size;  // scale to make each about one unit across
  for (size_t i = 0; i < meshes.size(); ++i) {
    subs.push_back(build_sub_scene_accel(meshes[i], spheres[i]));
    const Bounds3& b = subs.back().tree.bounds;
    size.push_back(b.empty() ? 1.0f : 1.2f / std::max({b.extent().x, b.extent().y, b.extent().z}));
  }
  REQUIRE(subs[4].tree.bounds.empty());

  // ~150 instances: 6 teapots, then the rest in turn; spheres under uniform scale only in
  // half of them (the traversal does not care: an ellipsoid is a sphere in object space).
  std::vector<uint32_t> which;
  for (uint32_t k = 0; k < 150; ++k) which.push_back(k < 6 ? 0u : 1u + (k % 4));
  auto placements = [&](float time) {
    std::vector<InstancePlacement> placed;
    for (uint32_t k = 0; k < which.size(); ++k)
      placed.push_back({which[k], moving_transform(k, time, k % 2 == 0, size[which[k]]), ZK_NO_MATERIAL});
    return placed;
  };

  // Rays: random origins and directions in and around the instances, rays aimed at a point of
  // a random primitive, random [tmin, tmax] windows; directions of any length.
  auto make_rays = [&](const WorldScene& w, size_t count, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0), u(-1.0, 1.0);
    auto unit = [&] {
      for (;;) {
        const DVec3 v(u(rng), u(rng), u(rng));
        if (glm::dot(v, v) > 1e-4 && glm::dot(v, v) <= 1.0) return glm::normalize(v);
      }
    };
    std::vector<DevRay> rays;
    for (size_t i = 0; i < count; ++i) {
      DVec3 o(7.0 * u(rng), 7.0 * u(rng), 7.0 * u(rng)), d = unit();
      if (i % 3 != 0 && !w.prims.empty()) {  // aimed at a random primitive's point
        const WorldPrim& p = w.prims[std::uniform_int_distribution<size_t>(0, w.prims.size() - 1)(rng)];
        DVec3 target;
        if (!p.sphere) {
          double a = u01(rng), b = u01(rng);
          if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
          target = p.a + a * (p.b - p.a) + b * (p.c - p.a);
        } else {
          const DVec3 q = p.center + p.radius * unit();
          target = DVec3(glm::inverse(p.object_from_world) * glm::dvec4(q, 1.0));
        }
        d = glm::normalize(target - o);
      }
      d *= 0.3 + 2.0 * u01(rng);  // not unit length: t is in the ray's own units
      double tmin = 0.0, tmax = INFINITY;
      if (i % 5 == 4) tmin = 3.0 * u01(rng), tmax = tmin + 10.0 * u01(rng);
      DevRay r;
      r.org_tmin = {float(o.x), float(o.y), float(o.z), float(tmin)};
      r.dir_tmax = {float(d.x), float(d.y), float(d.z), float(tmax)};
      rays.push_back(r);
    }
    return rays;
  };

  // Each time's instances, world scene, rays and brute-force answers: computed once, traced
  // at every packet width.
  struct Frame {
    std::vector<InstancePlacement> placed;
    WorldScene world;
    std::vector<DevRay> rays;
    std::vector<BruteHit> ref;
  };
  const float times[] = {0.0f, 0.7f, 2.3f};
  std::vector<Frame> frames(3);
  for (const int width : {1, 8, 16}) {
    RayTracer tracer(cl, subs, width);
    REQUIRE(tracer.packet_width() == width);
    for (size_t ti = 0; ti < 3; ++ti) {
      Frame& f = frames[ti];
      if (f.placed.empty()) f.placed = placements(times[ti]);
      tracer.set_instances(f.placed);
      REQUIRE(tracer.instances().size() == f.placed.size());
      if (f.rays.empty()) {
        f.world = world_scene(subs, meshes, spheres, f.placed, tracer.instances());
        f.rays = make_rays(f.world, 3001, static_cast<uint32_t>(50 + ti));  // not a multiple of 8
        f.ref.resize(f.rays.size());
        for (size_t i = 0; i < f.rays.size(); ++i) f.ref[i] = brute_closest(f.world, f.rays[i]);
      }
      for (size_t i = 0; i < f.placed.size(); ++i)  // hit ids as the world scene numbers them
        REQUIRE(tracer.instances()[i].id_base == (i == 0 ? 0u : tracer.instances()[i - 1].id_base +
                                                                     subs[f.placed[i - 1].sub_scene].primitive_count()));
      const WorldScene& w = f.world;
      const std::vector<DevRay>& rays = f.rays;
      const std::vector<BruteHit>& ref = f.ref;
      const std::vector<DevHit> hits = tracer.closest(rays);
      const std::vector<zk_u32> occluded = tracer.occluded(rays);
      const WorldAgreement a = compare(w, rays, ref, hits, occluded);
      CAPTURE(width, times[ti], a.rays, a.hits, a.same, a.ties, a.edge_cases, a.wrong, a.max_rel_t, a.max_normal_error,
              a.occluded_vs_closest, a.occluded_vs_brute, a.bad_id, a.first_wrong);
      CHECK(a.wrong == 0);
      CHECK(a.bad_id == 0);
      CHECK(a.edge_cases <= a.rays / 500);
      CHECK(a.hits > a.rays / 3);
      CHECK(a.occluded_vs_closest == 0);
      CHECK(a.occluded_vs_brute == 0);
    }

    // An instance with empty bounds between others: ids of the ones after it do not move.
    {
      const std::vector<InstancePlacement> placed = {
          {1, translate({0, 0, 0}) * scale(Vec3(size[1])), ZK_NO_MATERIAL},
          {4, rotate(30.0f, {1, 0, 0}), ZK_NO_MATERIAL},
          {2, translate({2, 0, 0}) * scale(Vec3(size[2])), ZK_NO_MATERIAL}};
      tracer.set_instances(placed);
      REQUIRE(tracer.instances()[1].id_base == subs[1].primitive_count());
      REQUIRE(tracer.instances()[2].id_base == subs[1].primitive_count());
      const WorldScene w = world_scene(subs, meshes, spheres, placed, tracer.instances());
      const std::vector<DevRay> rays = make_rays(w, 801, 60);
      std::vector<BruteHit> ref(rays.size());
      for (size_t i = 0; i < rays.size(); ++i) ref[i] = brute_closest(w, rays[i]);
      const WorldAgreement a = compare(w, rays, ref, tracer.closest(rays), tracer.occluded(rays));
      CAPTURE(width, a.rays, a.hits, a.same, a.ties, a.edge_cases, a.wrong, a.bad_id, a.first_wrong);
      CHECK(a.wrong == 0);
      CHECK(a.bad_id == 0);
      CHECK(a.hits > a.rays / 4);
      CHECK(a.occluded_vs_closest == 0);
    }

    // Only an empty instance, and no instances at all: every ray misses.
    const std::vector<DevRay> rays = make_rays(WorldScene{}, 500, 61);
    for (const std::vector<InstancePlacement>& placed :
         {std::vector<InstancePlacement>{{4, glm::mat4(1.0f), ZK_NO_MATERIAL}}, std::vector<InstancePlacement>{}}) {
      tracer.set_instances(placed);
      const std::vector<DevHit> hits = tracer.closest(rays);
      const std::vector<zk_u32> occ = tracer.occluded(rays);
      size_t hit_count = 0, occ_count = 0;
      for (const DevHit& h : hits) hit_count += h.id != ZK_MISS;
      for (zk_u32 o : occ) occ_count += o;
      CAPTURE(width, placed.size(), hit_count, occ_count);
      CHECK(hit_count == 0);
      CHECK(occ_count == 0);
    }

    // Transforms that cannot place a sub-scene are refused, and the tracer keeps its instances.
    const std::vector<InstancePlacement> good = {{0, scale(Vec3(size[0])), ZK_NO_MATERIAL}};
    tracer.set_instances(good);
    const std::vector<DevHit> before = tracer.closest(rays);
    glm::mat4 nan_m(1.0f);
    nan_m[3][1] = NAN;
    glm::mat4 inf_m(1.0f);
    inf_m[0][0] = INFINITY;
    for (const glm::mat4& bad : {scale({1.0f, 0.0f, 1.0f}), scale({1e-5f, 1e-5f, 1e-5f}), nan_m, inf_m}) {
      std::vector<InstancePlacement> placed = good;
      placed.push_back({1, bad, ZK_NO_MATERIAL});
      CHECK_THROWS_AS(tracer.set_instances(placed), Error);
    }
    REQUIRE(tracer.instances().size() == 1);
    const std::vector<DevHit> after = tracer.closest(rays);
    size_t changed = 0;
    for (size_t i = 0; i < rays.size(); ++i) changed += before[i].id != after[i].id || before[i].t != after[i].t;
    CHECK(changed == 0);
  }
}
