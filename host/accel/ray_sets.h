// The benchmark's ray sets (issue #2 §6), made on the host so every engine traces the very
// same rays: primary rays from a pinhole camera framing the bounds, shadow rays from each
// primary hit to a point light, and one cosine-weighted hemisphere ray per hit.
#pragma once

#include <cstdint>
#include <vector>

#include "host/core/math.h"
#include "host/scene/mesh.h"
#include "host/scene/scene.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

struct PinholeCamera {
  Vec3 eye, forward, right, up;  // right/up scaled to the half-extent of the image plane at distance 1
  int width = 0, height = 0;
};

// A scene camera's image plane for an image of width × height.
PinholeCamera pinhole_from(const Camera& camera, int width, int height);

// Looks at the bounds' centre from the front (+z, a little above), 45° vertical field of
// view, far enough back that the bounding sphere fits (camera_framing).
PinholeCamera frame_bounds(const Bounds3& bounds, int width, int height);

// One ray through each pixel centre; tmin 0, tmax infinity. Rays come in 4×4 pixel tiles
// (tiles row by row, pixels row by row inside a tile), so that consecutive rays — a packet
// of 16 — are neighbours on screen. `pixels` receives each ray's pixel index (y·width + x).
std::vector<DevRay> primary_rays(const PinholeCamera& camera, std::vector<uint32_t>* pixels = nullptr);

// The point light at centre + (0.3, 1.5, 0.2)·R, R = half the bounds' diagonal.
Vec3 bench_light_position(const Bounds3& bounds);

// Geometric normal of triangle `id`, facing against `dir`.
Vec3 facing_normal(const Mesh& mesh, uint32_t id, const Vec3& dir);

// One shadow ray per hit: from the hit (lifted off the surface by 1e-4·R along the normal
// facing the light) to the light, tmax = 1 (the direction spans the whole distance).
// `origin_pixel` receives, per ray, the index of the primary ray it came from.
std::vector<DevRay> shadow_rays(const Mesh& mesh, const std::vector<DevRay>& primary,
                                const std::vector<DevHit>& hits, const Vec3& light,
                                std::vector<uint32_t>* origin_pixel = nullptr);

// One cosine-weighted hemisphere ray per hit, around the normal facing the viewer, drawn
// from a hash of the primary ray's index (its place in primary_rays' tile order); tmax infinity.
std::vector<DevRay> incoherent_rays(const Mesh& mesh, const std::vector<DevRay>& primary,
                                    const std::vector<DevHit>& hits);

// A counter-based hash (PCG-style) to [0, 1): the same inputs give the same number anywhere.
float hash_to_unit(uint32_t a, uint32_t b);

}  // namespace zrak
