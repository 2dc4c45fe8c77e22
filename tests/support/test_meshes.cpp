#include "tests/support/test_meshes.h"

#include <cmath>
#include <cstdlib>
#include <random>

#include "host/accel/primitive.h"

namespace zrak::test {

std::string source_path(const std::string& relative) {
  const char* dir = std::getenv("ZRAK_TEST_SOURCE_DIR");
  return std::string(dir != nullptr && *dir != '\0' ? dir : ZRAK_SOURCE_DIR) + "/" + relative;
}
std::string data_path(const std::string& relative) { return source_path("tests/data/" + relative); }
std::string bunny_path() { return source_path("scenes/bunny/bun_zipper.ply"); }

namespace {

Vec3 random_unit_vector(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (;;) {
    const Vec3 v(g(rng), g(rng), g(rng));
    const float l = glm::length(v);
    if (l > 1e-6f) return v / l;
  }
}

void add_triangle(Mesh& m, const Vec3& a, const Vec3& b, const Vec3& c) {
  const uint32_t base = static_cast<uint32_t>(m.positions.size());
  m.positions.insert(m.positions.end(), {a, b, c});
  m.triangles.push_back({base, base + 1, base + 2});
}

}  // namespace

Mesh random_soup(size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  Mesh m;
  for (size_t i = 0; i < count; ++i) {
    const Vec3 centre(u01(rng), u01(rng), u01(rng));
    const float size = 0.002f * std::pow(200.0f, u01(rng));  // 0.002 … 0.4
    add_triangle(m, centre + size * random_unit_vector(rng), centre + size * random_unit_vector(rng),
                 centre + size * random_unit_vector(rng));
  }
  validate_mesh(m);
  return m;
}

Mesh axis_planes() {
  Mesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int k = 0; k <= 4; ++k) {
      const float w = 0.25f * static_cast<float>(k);
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      // The quad spans the cube in u and v, split into a 2×2 grid of quads of 2 triangles.
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
          Vec3 p[4];
          for (int c = 0; c < 4; ++c) {
            p[c][axis] = w;
            p[c][u] = 0.5f * static_cast<float>(i + (c == 1 || c == 2));
            p[c][v] = 0.5f * static_cast<float>(j + (c >= 2));
          }
          add_triangle(m, p[0], p[1], p[2]);
          add_triangle(m, p[0], p[2], p[3]);
        }
    }
  validate_mesh(m);
  return m;
}

std::vector<DevRay> random_rays(const Mesh& mesh, size_t count, uint32_t seed) {
  return random_rays(mesh, {}, count, seed);
}

std::vector<Sphere3> random_spheres(size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  std::vector<Sphere3> out(count);
  for (Sphere3& s : out) {
    s.center = Vec3(u01(rng), u01(rng), u01(rng));
    s.radius = 0.002f * std::pow(100.0f, u01(rng));
  }
  return out;
}

std::vector<DevRay> random_rays(const Mesh& mesh, const std::vector<Sphere3>& spheres, size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  Bounds3 b = mesh.bounds();
  for (const Sphere3& s : spheres) {
    b.extend(s.center - Vec3(s.radius));
    b.extend(s.center + Vec3(s.radius));
  }
  const Vec3 lo = b.min - 0.5f * b.extent(), ext = 2.0f * b.extent();
  std::vector<DevRay> rays;
  rays.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    const int kind = static_cast<int>(i % 4);
    Vec3 o, d;
    float tmin = 0.0f, tmax = kInfinity;
    if (kind == 0) {  // anywhere around the mesh, any direction
      o = lo + Vec3(u01(rng), u01(rng), u01(rng)) * ext;
      d = random_unit_vector(rng);
    } else if (kind == 1 && !spheres.empty() && (mesh.triangle_count() == 0 || u01(rng) < 0.5f)) {
      // aimed at a point inside a random sphere: mostly hits
      o = lo + Vec3(u01(rng), u01(rng), u01(rng)) * ext;
      const Sphere3& s = spheres[std::min(spheres.size() - 1, static_cast<size_t>(u01(rng) * spheres.size()))];
      d = s.center + 0.9f * s.radius * random_unit_vector(rng) - o;
    } else if (kind == 1) {  // aimed at a point on a random triangle: mostly hits
      o = lo + Vec3(u01(rng), u01(rng), u01(rng)) * ext;
      const size_t t = std::min(mesh.triangle_count() - 1, static_cast<size_t>(u01(rng) * mesh.triangle_count()));
      float s = u01(rng), r = u01(rng);
      if (s + r > 1.0f) {
        s = 1.0f - s;
        r = 1.0f - r;
      }
      const Vec3 target = mesh.vertex(t, 0) + s * (mesh.vertex(t, 1) - mesh.vertex(t, 0)) +
                          r * (mesh.vertex(t, 2) - mesh.vertex(t, 0));
      d = target - o;  // not normalised: t = 1 at the target
    } else if (kind == 2) {  // starting inside the bounds (inside leaves)
      o = b.min + Vec3(u01(rng), u01(rng), u01(rng)) * b.extent();
      d = random_unit_vector(rng) * (0.1f + 2.0f * u01(rng));
    } else {  // a window [tmin, tmax] on the ray
      o = lo + Vec3(u01(rng), u01(rng), u01(rng)) * ext;
      d = random_unit_vector(rng);
      const float l = glm::length(ext);
      tmin = u01(rng) * l;
      tmax = tmin + u01(rng) * l;
    }
    rays.push_back(make_ray(o, d, tmin, tmax));
  }
  return rays;
}

std::vector<DevRay> axis_rays(size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> grid(-1, 9);  // multiples of 1/8: on and between the planes
  std::uniform_int_distribution<int> pick(0, 5);
  std::vector<DevRay> rays;
  rays.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    const int dir_code = pick(rng);
    const int axis = dir_code / 2;
    Vec3 d(0.0f);
    d[axis] = dir_code % 2 ? 1.0f : -1.0f;
    Vec3 o;
    for (int a = 0; a < 3; ++a) o[a] = 0.125f * static_cast<float>(grid(rng));
    o[axis] = d[axis] > 0 ? -0.5f : 1.5f;
    if (i % 3 == 0) o[axis] = 0.125f * static_cast<float>(grid(rng));  // some start inside
    rays.push_back(make_ray(o, d, 0.0f, kInfinity));
  }
  return rays;
}

}  // namespace zrak::test

#include <algorithm>
#include <atomic>
#include <thread>

#include "host/accel/kdtree.h"

namespace zrak::test {

std::vector<DevHit> brute_force(const Mesh& mesh, const std::vector<DevPrimitive>& tris,
                                const std::vector<DevRay>& rays) {
  return brute_force(mesh, {}, tris, rays);
}

std::vector<DevHit> brute_force(const Mesh& mesh, const std::vector<Sphere3>& spheres,
                                const std::vector<DevPrimitive>& tris, const std::vector<DevRay>& rays) {
  // Primitives in groups of kGroup by the Morton order of their box centres, groups in
  // super-groups of kGroup: boxes that are tight, so that a ray skips most of them. Since
  // ties break by id (zk_closer), the order primitives are tested in cannot change the answer.
  constexpr size_t kGroup = 32;
  std::vector<Bounds3> boxes(tris.size());
  Bounds3 all;
  for (size_t i = 0; i < tris.size(); ++i) {
    Bounds3& b = boxes[i];
    if (i < mesh.triangle_count()) {
      for (int k = 0; k < 3; ++k) b.extend(mesh.vertex(i, k));
    } else {
      const Sphere3& s = spheres.at(i - mesh.triangle_count());
      b.min = s.center - Vec3(s.radius);
      b.max = s.center + Vec3(s.radius);
    }
    all.extend(b);
  }
  auto morton = [&](const Bounds3& b) {
    uint64_t code = 0;
    const Vec3 c = (b.center() - all.min) / glm::max(all.extent(), Vec3(1e-30f));
    uint32_t q[3];
    for (int a = 0; a < 3; ++a) q[a] = static_cast<uint32_t>(std::clamp(c[a], 0.0f, 1.0f) * 2097151.0f);
    for (int bit = 20; bit >= 0; --bit)
      for (int a = 0; a < 3; ++a) code = (code << 1) | ((q[a] >> bit) & 1u);
    return code;
  };
  std::vector<std::pair<uint64_t, uint32_t>> keyed(tris.size());
  for (size_t i = 0; i < tris.size(); ++i) keyed[i] = {morton(boxes[i]), static_cast<uint32_t>(i)};
  std::sort(keyed.begin(), keyed.end());
  std::vector<uint32_t> order(tris.size());
  for (size_t i = 0; i < tris.size(); ++i) order[i] = keyed[i].second;
  std::vector<Bounds3> groups((tris.size() + kGroup - 1) / kGroup), supers((groups.size() + kGroup - 1) / kGroup);
  for (size_t i = 0; i < tris.size(); ++i) groups[i / kGroup].extend(boxes[order[i]]);
  // Padding: far more than the rounding of the slab test below, so it never culls a hit.
  const float pad = all.empty() ? 0.0f : 1e-4f * glm::length(all.extent());
  for (Bounds3& g : groups) g.min -= Vec3(pad), g.max += Vec3(pad);
  for (size_t g = 0; g < groups.size(); ++g) supers[g / kGroup].extend(groups[g]);

  auto trace = [&](const DevRay& ray) {
    DevHit hit{ray.dir_tmax.w, ZK_MISS, 0.0f, 0.0f};
    const Vec3 org = ray_org(ray), dir = ray_dir(ray);
    // Slab test in double, with NaN (origin on a face of an axis-parallel ray) not culling.
    auto meets = [&](const Bounds3& box) {
      double t0 = ray.org_tmin.w, t1 = ray.dir_tmax.w;
      for (int a = 0; a < 3 && t0 <= t1; ++a) {
        if (dir[a] == 0.0f) {
          if (org[a] < box.min[a] || org[a] > box.max[a]) t0 = kInfinity;
          continue;
        }
        double ta = (static_cast<double>(box.min[a]) - org[a]) / dir[a];
        double tb = (static_cast<double>(box.max[a]) - org[a]) / dir[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
      return t0 <= t1;
    };
    for (size_t sg = 0; sg < supers.size(); ++sg) {
      if (!meets(supers[sg])) continue;
      for (size_t g = sg * kGroup; g < std::min(groups.size(), (sg + 1) * kGroup); ++g) {
        if (!meets(groups[g])) continue;
        for (size_t k = g * kGroup; k < std::min(tris.size(), (g + 1) * kGroup); ++k) {
          const uint32_t i = order[k];
          float t, u, v;
          if (intersect_primitive(tris[i], org, dir, ray.org_tmin.w, hit.t, t, u, v) && zk_closer(t, i, hit.t, hit.id))
            hit = {t, i, u, v};
        }
      }
    }
    return hit;
  };

  std::vector<DevHit> out(rays.size());
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t begin; (begin = next.fetch_add(256)) < rays.size();)
      for (size_t i = begin; i < std::min(rays.size(), begin + 256); ++i) out[i] = trace(rays[i]);
  };
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < std::max(1u, std::thread::hardware_concurrency()); ++t) threads.emplace_back(work);
  for (std::thread& t : threads) t.join();
  return out;
}

namespace {
// Whether a hit is one float rounding could lose: within 1e-5 (barycentric) of a triangle's
// edge, or on a ray that passes within 1e-4 of the radius of a sphere's centre (tangent).
bool grazes(const DevPrimitive& p, const DevRay& ray, const DevHit& h) {
  if (ZK_AS_U32(p.n.w) != ZK_PRIM_SPHERE) return std::min({h.u, h.v, 1.0f - h.u - h.v}) < 1e-5f;
  const DVec3 c(p.n.x, p.n.y, p.n.z), o(ray_org(ray)), d = glm::normalize(DVec3(ray_dir(ray)));
  const double miss_distance = glm::length((o - c) - glm::dot(o - c, d) * d);
  return std::fabs(miss_distance - p.b.x) < 1e-4 * p.b.x;
}
}  // namespace

Agreement compare_hits(const std::vector<DevPrimitive>& tris, const std::vector<DevRay>& rays,
                       const std::vector<DevHit>& reference, const std::vector<DevHit>& tested, double tolerance) {
  Agreement a;
  a.rays = rays.size();
  for (size_t i = 0; i < rays.size(); ++i) {
    const DevHit& r = reference[i];
    const DevHit& h = tested[i];
    a.hits += r.id != ZK_MISS;
    if (r.id == ZK_MISS && h.id == ZK_MISS) {
      ++a.same;
      continue;
    }
    if (r.id != ZK_MISS && h.id != ZK_MISS) {
      const double rel = std::fabs(static_cast<double>(h.t) - r.t) / std::max(1e-30, std::fabs(static_cast<double>(r.t)));
      if (rel <= tolerance) {
        a.max_rel_t = std::max(a.max_rel_t, rel);
        // The barycentrics the tested hit reports against the triangle's own at that ray.
        float t, u, v;
        const bool hit = intersect_primitive(tris[h.id], ray_org(rays[i]), ray_dir(rays[i]), rays[i].org_tmin.w,
                                             rays[i].dir_tmax.w, t, u, v);
        const double uv = hit ? std::max(std::fabs(static_cast<double>(h.u) - u), std::fabs(static_cast<double>(h.v) - v))
                              : 1.0;
        if (hit) a.max_uv = std::max(a.max_uv, uv);
        if (r.id == h.id) {  // the right triangle: the barycentrics must be its own too
          ++(uv <= tolerance ? a.same : a.wrong);
          continue;
        }
        // A tie: the tested triangle really is hit at that distance too.
        if (r.id != h.id && hit && uv <= tolerance &&
            std::fabs(static_cast<double>(t) - r.t) <= tolerance * std::fabs(static_cast<double>(r.t))) {
          ++a.ties;
          continue;
        }
      }
    }
    // Hit/miss (or which surface) differ: acceptable only where a hit grazes an edge.
    const bool graze = (r.id != ZK_MISS && grazes(tris[r.id], rays[i], r)) || (h.id != ZK_MISS && grazes(tris[h.id], rays[i], h));
    ++(graze ? a.edge_cases : a.wrong);
  }
  return a;
}

}  // namespace zrak::test
