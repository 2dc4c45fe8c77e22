// Meshes and ray sets the tests share: seeded, so every run checks the same cases.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/accel/primitive.h"
#include "host/scene/mesh.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak::test {

// The repository's files the tests read: under $ZRAK_TEST_SOURCE_DIR when it is set (a copy of
// them elsewhere: tools/gpu-check.sh runs the [cl] tests from its bundle on a machine without
// this source tree), else in the source tree the tests were built from.
std::string source_path(const std::string& relative);  // scenes/…, kernels/…
std::string data_path(const std::string& relative);    // tests/data/…
std::string bunny_path();                               // scenes/bunny/bun_zipper.ply

// `count` random triangles in the unit cube (sizes from tiny to large), seeded.
Mesh random_soup(size_t count, uint32_t seed);

// Axis-aligned quads on the planes x, y, z = k/4 (k = 0..4) of the unit cube: many
// triangles lying exactly in split planes.
Mesh axis_planes();

// A mix of rays for `mesh`: origins in the bounds grown by 50 % with directions on the
// sphere, rays aimed at random points of random triangles, rays starting inside the bounds,
// and random [tmin, tmax] windows. Seeded.
std::vector<DevRay> random_rays(const Mesh& mesh, size_t count, uint32_t seed);
// The same over a mesh and spheres: half the aimed rays aim at random spheres.
std::vector<DevRay> random_rays(const Mesh& mesh, const std::vector<Sphere3>& spheres, size_t count, uint32_t seed);

// `count` spheres in the unit cube, radii 0.002 … 0.2, some overlapping, seeded.
std::vector<Sphere3> random_spheres(size_t count, uint32_t seed);

// Rays running exactly along the axes, lying in the planes of axis_planes().
std::vector<DevRay> axis_rays(size_t count, uint32_t seed);

}  // namespace zrak::test

namespace zrak::test {

// brute_closest for every ray, on all cores: the same answer bit for bit. To be fast enough
// for 100k rays on 200k triangles it skips groups of 32 triangles near one another (and
// groups of 32 such groups) whose padded bounding box the ray misses, which cannot change
// the answer, nor can the order it tests the rest in (ties break by id); a test checks it
// against plain brute_closest.
std::vector<DevHit> brute_force(const Mesh& mesh, const std::vector<DevPrimitive>& tris,
                                const std::vector<DevRay>& rays);
std::vector<DevHit> brute_force(const Mesh& mesh, const std::vector<Sphere3>& spheres,
                                const std::vector<DevPrimitive>& prims, const std::vector<DevRay>& rays);

// How a traversal's answers compare with brute force's.
struct Agreement {
  size_t rays = 0, hits = 0;
  size_t same = 0;         // same triangle (t within tolerance)
  size_t ties = 0;         // another triangle at the same distance (shared edge or vertex)
  size_t edge_cases = 0;   // hit/miss differ, but the hit lies within 1e-5 of its triangle's edge
  size_t wrong = 0;        // anything else, or the right triangle with other barycentrics
  double max_rel_t = 0.0;  // worst relative t difference over same/tie rays
  double max_uv = 0.0;     // worst barycentric (u, v) difference over same/tie rays
};

// `tolerance`: relative t difference allowed; barycentrics may differ by as much in absolute
// terms (they are weights in [0, 1]).
Agreement compare_hits(const std::vector<DevPrimitive>& tris, const std::vector<DevRay>& rays,
                       const std::vector<DevHit>& reference, const std::vector<DevHit>& tested, double tolerance);

}  // namespace zrak::test
