// The Whitted renderer's frame loop (docs/architecture.md, "One frame"): pixels in tile order,
// cut into batches that fit the device; per batch generate_camera_rays → intersect_closest →
// shade_surface → intersect_any (shadow rays) → accumulate; then resolve.
//
//   Renderer renderer(cl, scene);                    // bakes, builds the tree, uploads
//   RenderStats stats;
//   std::vector<float> rgb = renderer.render(scene.settings, &stats);
//
// Direct light from point and rectangle lights with hard/soft shadows, the ambient term,
// textured materials, anti-aliasing; mirror, glossy (at the camera ray's hit) and refracted
// rays with absorption, to the maximum depth: each depth's rays are one path queue, traced
// and shaded in turn. Area lights (rectangle, sphere, disk) are sampled uniformly over their
// surface; a rectangle and a disk light one side only.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "host/accel/kdtree.h"
#include "host/cl/buffer.h"
#include "host/cl/context.h"
#include "host/cl/program.h"
#include "host/render/ray_tracer.h"
#include "host/scene/scene.h"
#include "host/scene/scene_geometry.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

// The stages, named as their kernels and files (kernels/stages/<name>.cl).
enum class Stage { kGenerateCameraRays, kIntersectClosest, kShadeSurface, kIntersectAny, kAccumulate, kResolve };
constexpr int kStageCount = 6;
const char* stage_name(Stage s);

struct RenderStats {
  std::array<double, kStageCount> stage_ms{};  // device time per stage (profiling events)
  size_t camera_rays = 0, secondary_rays = 0, shadow_rays = 0;
  int max_depth_reached = 0;
  int batches = 0;
  int shade_chunks = 0;                        // shade_surface launches (queue chunks)
  size_t queue_bytes = 0;                      // device memory of this frame's ray queues and sums
  size_t queue_capacity = 0;                   // rays per path queue (and camera rays per batch)
  double total_ms = 0.0;                       // wall time of render()
};

class Renderer {
 public:
  // Bakes the static geometry and every sub-scene, builds their trees (once), uploads, and
  // places the scene's instances. packet_width: rays per work item in the traversal
  // kernels (0: the device's default, see ClContext); the image does not depend on it.
  Renderer(ClContext& cl, const Scene& scene, int packet_width = 0);

  // Moving content, every frame: the scene's instances where they are now (the same
  // sub-scenes as at construction; the static geometry stays put). Rebuilds the top level.
  RayTracer::UpdateTimes set_instances(const std::vector<Instance>& instances);
  void set_camera(const Camera& camera) { camera_ = camera; }
  void set_lights(const std::vector<Light>& lights);

  // Linear RGB, rows top to bottom, width × height of `settings`. `progress`, when given, is
  // called after every batch with the fraction of camera rays done.
  std::vector<float> render(const RenderSettings& settings, RenderStats* stats = nullptr,
                            const std::function<void(double)>& progress = {});

  // The kd-tree of the static geometry (sub-scene 0) and of each sub-scene after it.
  const std::vector<KdBuildStats>& tree_stats() const { return tree_stats_; }

  // Device memory a frame's queues may take (0: the default, a quarter of the device's
  // memory and at most its largest allocation). A frame never needs more: camera rays come
  // in batches, and each depth's queue is shaded in chunks whose children fit the next one.
  void set_memory_budget(size_t bytes) { memory_budget_ = bytes; }

 private:
  ClContext& cl_;
  std::string scene_path_;  // the scene's file, for messages
  Camera camera_;
  std::vector<DevLight> light_records_;
  size_t material_count_ = 0;
  std::vector<SceneGeometry> geometry_;  // static, then each sub-scene (released once uploaded)
  std::vector<KdBuildStats> tree_stats_;
  RayTracer tracer_;
  float ray_epsilon_ = 0.0f;

  // The scene's shading data.
  ClBuffer<zk_f4> positions_, normals_, spheres_;
  ClBuffer<Vec2> uvs_;
  ClBuffer<glm::uvec4> triangles_;
  ClBuffer<zk_u32> prim_material_;
  ClBuffer<DevMaterial> materials_;
  ClBuffer<DevTexture> textures_;
  ClBuffer<float> texels_;
  ClBuffer<DevLight> lights_;

  // Per frame and per batch: a path queue per depth (its rays, their states and hits).
  struct PathQueue {
    ClBuffer<DevRay> rays;
    ClBuffer<DevPathState> paths;
    ClBuffer<DevHit> hits;
  };
  struct FrameWork;
  ClBuffer<zk_u32> pixel_order_;
  std::vector<PathQueue> queues_;
  ClBuffer<DevRay> shadow_rays_;
  ClBuffer<DevShadowInfo> shadow_info_;
  ClBuffer<zk_u32> occluded_;
  ClBuffer<DevQueueCounters> counters_;  // what shade_surface wrote to the queues
  ClBuffer<int64_t> sums_;
  ClBuffer<zk_f4> image_;

  Kernel generate_, shade_, accumulate_, resolve_;
  size_t memory_budget_ = 0;

  // Traces depth `depth`'s queue (count rays) and shades it chunk by chunk, each chunk's
  // shadow rays traced and accumulated and its children traced (recursively) before the next.
  void trace_depth(FrameWork& work, zk_u32 depth, zk_u32 count);
};

}  // namespace zrak
