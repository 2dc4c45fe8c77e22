// The Whitted renderer's frame loop (docs/architecture.md, "One frame"): pixels in tile order,
// cut into batches that fit the device; per batch generate_camera_rays → intersect_closest →
// shade_surface → intersect_any (shadow rays) → accumulate; then resolve.
//
//   Renderer renderer(cl, scene);                    // bakes, builds the tree, uploads
//   RenderStats stats;
//   std::vector<float> rgb = renderer.render(scene.settings, &stats);
//
// Several devices (docs/architecture.md, "Several devices") share a frame: each holds its
// own copy of the scene and pulls batches of camera rays from one queue; the image is the one
// a single device of the same kind gives, bit for bit.
//
//   ClContexts devices(select_devices("0,1"));
//   Renderer renderer(devices.get(), scene);
//
// Progressive refinement (docs/architecture.md, "Determinism"): accumulate()
// instead of render() adds the frame's samples to those of the frames before it while
// nothing that changes the image changed, and returns the mean of them all.
//
// Direct light from point and rectangle lights with hard/soft shadows, the ambient term,
// textured materials, anti-aliasing; mirror, glossy (at the camera ray's hit) and refracted
// rays with absorption, to the maximum depth: each depth's rays are one path queue, traced
// and shaded in turn. Area lights (rectangle, sphere, disk) are sampled uniformly over their
// surface; a rectangle and a disk light one side only.
#pragma once

#include <array>
#include <cstdint>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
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
enum class Stage {
  kGenerateCameraRays, kIntersectClosest, kShadeSurface, kIntersectAny, kAccumulate, kResolve,
  kReorderRays  // the ray sort before tracing a reflected/refracted or shadow queue (set_ray_order)
};
constexpr int kStageCount = 7;
const char* stage_name(Stage s);

// One device's part of a frame.
struct DeviceShare {
  std::string name;         // DeviceInfo::name
  int index = -1;           // DeviceInfo::index (its place in list_devices())
  int batches = 0;          // batches of camera rays it took
  size_t camera_rays = 0;   // the camera rays in them
  double device_ms = 0.0;   // its stages' device time
};

struct RenderStats {
  std::array<double, kStageCount> stage_ms{};  // device time per stage (profiling events), summed over the devices
  size_t camera_rays = 0, secondary_rays = 0, shadow_rays = 0;
  int max_depth_reached = 0;
  int batches = 0;
  int shade_chunks = 0;                        // shade_surface launches (queue chunks)
  // Several devices: the most on one device.
  size_t queue_bytes = 0;                      // device memory of this frame's ray queues and sums
  size_t queue_capacity = 0;                   // rays per path queue (and camera rays per batch)
  double total_ms = 0.0;                       // wall time of render()
  std::vector<DeviceShare> devices;            // each device's share, in the renderer's order
};

// What resolve multiplies a pixel sum by for `samples` samples per pixel: 1 / (ZK_FIXED_ONE ×
// samples), computed on the host (so that it is the same correctly rounded float whatever
// the device's division).
float resolve_scale(uint32_t samples);
// The resolve stage on the host, bit for bit (float(sum) × resolve_scale, both correctly
// rounded): linear RGB, 3 floats per pixel, from 3 sums per pixel.
std::vector<float> resolve_sums(const std::vector<int64_t>& sums, uint32_t samples);

class Renderer {
 public:
  // Bakes the static geometry and every sub-scene, builds their trees (once), uploads, and
  // places the scene's instances. packet_width: rays per work item in the traversal
  // kernels (0: the device's default, see ClContext); the image does not depend on it.
  Renderer(ClContext& cl, const Scene& scene, int packet_width = 0);
  // The same on several devices (at least one; the first resolves the image): the trees are
  // built once and every device gets its own copy of them and of the shading data.
  // packet_width 0 gives each device its own default.
  Renderer(const std::vector<ClContext*>& devices, const Scene& scene, int packet_width = 0);
  ~Renderer();
  size_t device_count() const { return devices_.size(); }

  // Moving content, every frame: the scene's instances where they are now (the same
  // sub-scenes as at construction; the static geometry stays put). Rebuilds the top level
  // (on each device: the times returned are their sum).
  // What they are given restarts the accumulation (below) only when it differs from what the
  // renderer had (the camera: seen by the next accumulate()), so a caller may call them every
  // frame with the same values.
  RayTracer::UpdateTimes set_instances(const std::vector<Instance>& instances);
  // Geometry whose vertices move (docs/architecture.md, "Deforming sub-scenes"), before
  // set_instances each frame: scene sub-scenes `which` (indices into `sub_scenes`, the
  // scene's) are baked again, their kd-trees rebuilt on the host and uploaded with their
  // vertices' positions and normals. Each keeps its topology: the same meshes, vertex and
  // triangle counts, spheres and materials as at construction (else an Error). A sub-scene
  // whose vertices and spheres are the same bytes as at its last update (a paused animation)
  // is left alone; any other restarts the accumulation.
  struct DeformTimes {
    double bake_ms = 0.0, build_ms = 0.0, upload_ms = 0.0;  // upload: summed over the devices
    double total_ms() const { return bake_ms + build_ms + upload_ms; }
  };
  DeformTimes update_sub_scenes(const std::vector<SubScene>& sub_scenes, const std::vector<uint32_t>& which);
  void set_camera(const Camera& camera) { camera_ = camera; }
  void set_lights(const std::vector<Light>& lights);

  // Linear RGB, rows top to bottom, width × height of `settings`: samples first_sample …
  // first_sample + samples_per_pixel − 1 of every pixel, their mean. `progress`, when given,
  // is called after every batch with the fraction of camera rays done (with several devices,
  // from their threads, one call at a time). Restarts the accumulation (it reuses its pixel
  // sums). An error on any device is the frame's error, thrown here once every device stopped.
  std::vector<float> render(const RenderSettings& settings, RenderStats* stats = nullptr,
                            const std::function<void(double)>& progress = {});

  // Progressive refinement: adds settings.samples_per_pixel samples of every pixel, numbered
  // from accumulated_samples() on and all jittered, to the pixel sums the previous calls
  // left, and returns the mean of all of them. So frames of n1, n2, … samples give, bit for
  // bit, the image render() gives with n1 + n2 + … samples (and jitter on). It starts again
  // from sample 0 by itself when something that changes the image changed since the previous
  // call: the camera (set_camera), the lights (set_lights), the instances' placement
  // (set_instances), a setting (any but samples_per_pixel, tile_size, first_sample and
  // jitter, which only say how the samples are drawn), or when render() ran in between.
  // settings.first_sample and settings.jitter are ignored.
  std::vector<float> accumulate(const RenderSettings& settings, RenderStats* stats = nullptr);
  // The pixel sums the last render() or accumulate() resolved (all devices' parts added): 3 per
  // pixel (R, G, B), rows top to bottom, fixed point (ZK_FIXED_ONE per unit). resolve_sums()
  // of them with that call's sample count is, bit for bit, the image it returned; sums of
  // disjoint sample ranges add up (wrapping, as the atomics do) to the sums of their union
  // (`zrak render --sums`, `zrak merge`; docs/zsum-format.md). Empty before the first frame.
  std::vector<int64_t> pixel_sums() const;

  // The next accumulate() starts from sample 0.
  void reset_accumulation() { accumulated_ = 0; }
  // Samples per pixel in the last accumulate()'s image; 0 after a restart.
  int accumulated_samples() const { return static_cast<int>(accumulated_); }

  // The kd-tree of the static geometry (sub-scene 0) and of each sub-scene after it.
  const std::vector<KdBuildStats>& tree_stats() const { return tree_stats_; }

  // Where the constructor's time went, in milliseconds of wall time.
  struct SetupTimes {
    double bake_ms = 0;    // meshes and spheres into world (or sub-scene) space
    double trees_ms = 0;   // every kd-tree, side by side
    double upload_ms = 0;  // trees, primitives, shading data, materials and textures to the device
  };
  const SetupTimes& setup_times() const { return setup_times_; }

  // Device memory a frame's queues may take on each device (0: the default, a quarter of the
  // device's memory and at most its largest allocation). A frame never needs more: camera rays
  // come in batches, and each depth's queue is shaded in chunks whose children fit the next one.
  void set_memory_budget(size_t bytes) { memory_budget_ = bytes; }

  // Whether reflected/refracted and shadow queues are sorted on the device before they are
  // traced (RayTracer::Order; camera rays go in tile order). Images are the same either way.
  void set_ray_order(RayTracer::Order secondary) { secondary_order_ = secondary; }

 private:
  // One device's copy of the scene, its ray queues, pixel sums and kernels (renderer.cpp).
  class Device;
  struct FrameWork;
  std::string scene_path_;  // the scene's file, for messages
  Camera camera_;
  std::vector<DevLight> light_records_;
  std::vector<InstancePlacement> placements_;  // as last given to set_instances
  size_t material_count_ = 0;
  // Materials rays may pass (kernels/lib/nonopaque.cl): alpha-MASK cut-outs; kt > 0 somewhere.
  bool has_mask_ = false, has_transmission_ = false;
  SetupTimes setup_times_;  // before geometry_: its initializer fills it
  std::vector<SceneGeometry> geometry_;  // static, then each sub-scene (released once uploaded)
  std::vector<KdBuildStats> tree_stats_;
  // Per geometry (static, then each sub-scene): its first vertex and sphere in the shading
  // arrays, and its vertex, triangle and sphere counts (update_sub_scenes checks the topology against them).
  struct GeometrySpan {
    size_t vertex_base = 0, vertices = 0, triangles = 0, sphere_base = 0, spheres = 0;
  };
  std::vector<GeometrySpan> geometry_spans_;
  // update_sub_scenes: each deforming sub-scene's last vertex records (positions, normals,
  // spheres, one after the other), to leave unchanged ones alone.
  std::map<uint32_t, std::vector<zk_f4>> deformed_;
  std::vector<std::unique_ptr<Device>> devices_;  // the first resolves the image
  float ray_epsilon_ = 0.0f;

  size_t memory_budget_ = 0;
  RayTracer::Order secondary_order_ = RayTracer::Order::kAsGiven;

  // Progressive refinement: the samples per pixel in the pixel sums and the frame they were
  // drawn with (its spp, first_sample and jitter zeroed): another frame means another image.
  zk_u32 accumulated_ = 0;
  DevFrame accumulated_frame_{};

  // The first device's tracer: the top level and the instances, the same on every device.
  const RayTracer& tracer() const;
  // The frame as accumulate() compares it: everything the stages see but how samples are drawn.
  DevFrame image_frame(const RenderSettings& settings) const;
  // Draws samples settings.first_sample … of every pixel into the pixel sums (zeroed first
  // when `clear_sums`) and resolves them as `resolve_samples` samples per pixel.
  std::vector<float> draw(const RenderSettings& settings, bool clear_sums, zk_u32 resolve_samples,
                          RenderStats* stats, const std::function<void(double)>& progress);
};

}  // namespace zrak
