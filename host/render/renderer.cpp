#include "host/render/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>

#include "host/core/check.h"
#include "host/core/timing.h"
#include "host/device/flatten.h"
#include "host/accel/ray_sets.h"

namespace zrak {
namespace {

// Camera rays per batch at most; fewer when the shadow queue would not fit the budget.
constexpr size_t kMaxBatchRays = size_t(1) << 18;  // a 1024² frame in 4 batches: a moving progress bar
// Several devices: a batch holds at most 1/(4 × devices) of the frame's camera rays (but
// never fewer than kMinSharedBatchRays), so that the last batches are short and the devices
// finish close together (docs/architecture.md, "Several devices").
constexpr size_t kBatchesPerDevice = 4;
constexpr size_t kMinSharedBatchRays = 1024;

// Pixel indices in tile order: tiles row by row, pixels row by row inside a tile.
std::vector<zk_u32> tile_order(int width, int height, int tile) {
  std::vector<zk_u32> order;
  order.reserve(static_cast<size_t>(width) * height);
  for (int ty = 0; ty < height; ty += tile)
    for (int tx = 0; tx < width; tx += tile)
      for (int y = ty; y < std::min(ty + tile, height); ++y)
        for (int x = tx; x < std::min(tx + tile, width); ++x) order.push_back(static_cast<zk_u32>(y * width + x));
  return order;
}

double event_ms(cl_event e) {
  cl_ulong start = 0, end = 0;
  ZK_CL_CHECK(clGetEventProfilingInfo(e, CL_PROFILING_COMMAND_START, sizeof start, &start, nullptr));
  ZK_CL_CHECK(clGetEventProfilingInfo(e, CL_PROFILING_COMMAND_END, sizeof end, &end, nullptr));
  return static_cast<double>(end - start) * 1e-6;
}

// The static geometry (world space) and every sub-scene (its own space), baked.
std::vector<SceneGeometry> bake_all(const Scene& scene) {
  std::vector<SceneGeometry> out;
  out.push_back(bake_scene_geometry(scene));
  for (const SubScene& sub : scene.sub_scenes)
    out.push_back(bake_geometry(sub.meshes, sub.spheres, scene.source + " (sub-scene '" + sub.name + "')"));
  return out;
}

// Every tree at once on the kd-tree builder's threads (the static geometry's first): many
// small sub-scenes build side by side, and the big tree gets the cores they leave free.
std::vector<SubSceneAccel> build_accels(const std::vector<SceneGeometry>& geometry,
                                        std::vector<KdBuildStats>* stats) {
  std::vector<SubSceneAccel> out(geometry.size());
  run_in_parallel(geometry.size(),
                  [&](size_t i) { out[i] = build_sub_scene_accel(geometry[i].mesh, geometry[i].spheres); });
  for (const SubSceneAccel& a : out) stats->push_back(a.tree.stats);
  return out;
}

// f(), adding its wall time to *ms.
template <typename F>
auto timed(double* ms, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  auto result = f();
  *ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace

const char* stage_name(Stage s) {
  static const char* names[kStageCount] = {"generate_camera_rays", "intersect_closest", "shade_surface",
                                           "intersect_any",        "accumulate",        "resolve",
                                           "reorder_rays"};
  return names[static_cast<int>(s)];
}

struct Renderer::FrameWork {
  DevFrame frame{};
  // Kernels for surfaces rays may pass (intersect_nonopaque.cl), only where the scene has any:
  // closest hits past cut-outs; shadow rays past cut-outs or through transmitting surfaces.
  bool masked = false, passable_shadows = false;
  size_t shadows_per_ray = 0;  // shadow rays one path ray may spawn
  size_t capacity = 0;         // rays per path queue
  size_t shadow_capacity = 0;  // rays in the shadow queue
  RenderStats stats;
  std::vector<int64_t> sums;  // several devices: this one's pixel sums, to be added into the first's
  // Released however the frame ends. A deque: timed()'s pointer is written by the driver only
  // when the kernel is enqueued, after the sort kernels' own timed() calls (RayTracer::enqueue_*'s
  // EventSink) have added theirs; a vector's growth moved the element and PoCL wrote the event
  // into freed memory (make test-sanitize: leaked events in the sorted-queue test).
  std::deque<std::pair<Stage, ClHandle<cl_event>>> events;

  cl_event* timed(Stage s) {
    events.emplace_back(s, ClHandle<cl_event>());
    return events.back().second.out();
  }
  // Rays one path ray at `depth` may send on: G glossy (or one mirror) + one refracted at
  // the camera ray's hit, a mirror + a refracted one deeper, none at the maximum depth.
  size_t children(zk_u32 depth) const {
    if (depth >= frame.max_depth) return 0;
    return depth == 0 ? frame.glossy_samples + 1 : 2;
  }
};

namespace {

// A frame's camera rays, handed out in batches to the devices' threads.
struct CameraRays {
  size_t total = 0;                 // in the frame
  std::atomic<size_t> next{0};      // the first not handed out yet
  std::atomic<size_t> done{0};      // traced
  std::atomic<bool> failed{false};  // a device failed: the others take no more batches
  const std::function<void(double)>* progress = nullptr;
  std::mutex progress_mutex;        // one progress call at a time

  void traced(size_t n) {
    const size_t d = done += n;
    if (!progress || !*progress) return;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    (*progress)(static_cast<double>(d) / static_cast<double>(total));
  }
};

}  // namespace

// One device's part of the renderer (docs/architecture.md, "Several devices"): its copy of
// the scene (trees, shading data, lights), its ray queues and pixel sums, its kernels. The
// members keep the names they had as the single-device Renderer's, so the stages read as
// they did there.
class Renderer::Device {
 public:
  Device(ClContext& cl, const std::vector<SubSceneAccel>& accels, int packet_width)
      : cl_(cl),
        tracer_(cl, accels, packet_width),
        // The tracer's program: shade_surface's queue slots follow its packet width (per ray on
        // the CPU path, per work-group on the GPU path), and one program is built, not two.
        generate_(tracer_.program(), "generate_camera_rays"),
        shade_(tracer_.program(), "shade_surface"),
        accumulate_(tracer_.program(), "accumulate"),
        resolve_(tracer_.program(), "resolve"),
        clear_sums_(tracer_.program(), "clear_sums"),
        shade_local_(shade_.local_size(cl, 64)) {}

  void upload_scene(const DevShading& shading, const std::vector<DevMaterial>& materials,
                    const DevTextureSet& textures, const std::vector<DevLight>& lights) {
    positions_.upload(cl_, shading.positions);
    normals_.upload(cl_, shading.normals);
    spheres_.upload(cl_, shading.spheres);
    uvs_.upload(cl_, shading.uvs);
    tangents_.upload(cl_, shading.tangents);
    triangles_.upload(cl_, shading.triangles);
    prim_material_.upload(cl_, shading.prim_material);
    materials_.upload(cl_, materials);
    textures_.upload(cl_, textures.descriptors);
    texels_.upload(cl_, textures.texels);
    lights_.upload(cl_, lights);
  }

  // Sizes the frame's queues from the memory budget (at most `batch_limit` camera rays a
  // batch), uploads the pixel order and zeroes the sums when `clear_sums`.
  void prepare(FrameWork& work, const std::vector<zk_u32>& pixel_order, size_t memory_budget, size_t batch_limit,
               bool clear_sums);
  // Takes batches of camera rays from `rays` and traces them until none is left.
  void trace_batches(FrameWork& work, CameraRays& rays);
  // Traces depth `depth`'s queue (count rays) and shades it chunk by chunk, each chunk's
  // shadow rays traced and accumulated and its children traced (recursively) before the next.
  void trace_depth(FrameWork& work, zk_u32 depth, zk_u32 count);

  ClContext& cl_;
  RayTracer tracer_;

  // The scene's shading data.
  ClBuffer<zk_f4> positions_, normals_, spheres_, tangents_;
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
  ClBuffer<zk_u32> pixel_order_;
  std::vector<PathQueue> queues_;
  ClBuffer<DevRay> shadow_rays_;
  ClBuffer<DevShadowInfo> shadow_info_;
  ClBuffer<zk_u32> occluded_;
  ClBuffer<DevQueueCounters> counters_;  // what shade_surface wrote to the queues
  ClBuffer<int64_t> sums_;
  ClBuffer<zk_f4> image_;

  Kernel generate_, shade_, accumulate_, resolve_, clear_sums_;
  size_t shade_local_;  // shade_surface's work-group size (its local scan is sized for it)
  RayTracer::Order secondary_order_ = RayTracer::Order::kAsGiven;  // the renderer's, set per frame
};

Renderer::Renderer(ClContext& cl, const Scene& scene, int packet_width)
    : Renderer(std::vector<ClContext*>{&cl}, scene, packet_width) {}

Renderer::Renderer(const std::vector<ClContext*>& devices, const Scene& scene, int packet_width) try
    : scene_path_(scene.source),
      camera_(scene.camera),
      light_records_(flatten_lights(scene.lights, scene.source)),
      material_count_(scene.materials.size()),
      has_mask_(std::any_of(scene.materials.begin(), scene.materials.end(),
                            [](const Material& m) { return m.alpha_mode == AlphaMode::kMask; })),
      has_transmission_(std::any_of(scene.materials.begin(), scene.materials.end(),
                                    [](const Material& m) { return m.kt.constant.x > 0.0f; })),
      geometry_(timed(&setup_times_.bake_ms, [&] { return bake_all(scene); })) {
  ZK_ASSERT(!devices.empty(), "a renderer needs a device");
  std::chrono::steady_clock::time_point trees_built;
  {
    // The trees are built once; each device gets its own copy (released here, once uploaded).
    const std::vector<SubSceneAccel> accels = timed(&setup_times_.trees_ms, [&] {
      auto built = build_accels(geometry_, &tree_stats_);
      trees_built = std::chrono::steady_clock::now();  // the upload starts here
      return built;
    });
    for (ClContext* cl : devices) devices_.push_back(std::make_unique<Device>(*cl, accels, packet_width));
  }
  const DevShading shading = flatten_shading(geometry_);
  for (size_t g = 0, base = 0, sphere_base = 0; g < geometry_.size(); ++g) {
    const Mesh& m = geometry_[g].mesh;
    geometry_spans_.push_back({base, m.positions.size(), m.triangle_count(), sphere_base, geometry_[g].spheres.size()});
    base += m.positions.size();
    sphere_base += geometry_[g].spheres.size();
  }
  geometry_ = {};
  std::vector<DevMaterial> materials = flatten_materials(scene.materials);
  // Without any tangents there is nothing to map a normal by (and shade_surface reads
  // tangents only for a normal-mapped material).
  if (shading.tangents.empty())
    for (DevMaterial& m : materials) m.normal_map.texture = ZK_NO_TEXTURE;
  const DevTextureSet textures = flatten_textures(scene.textures);
  for (const std::unique_ptr<Device>& d : devices_) d->upload_scene(shading, materials, textures, light_records_);
  set_instances(scene.instances);
  setup_times_.upload_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - trees_built).count();
  if (tracer().tlas().bounds.empty()) throw InputError(scene.source, "the scene has nothing to draw");
} catch (const DeviceMemoryError& e) {
  throw InputError(scene.source, std::string("the scene does not fit the device: ") + e.what());
}

Renderer::~Renderer() = default;

void Renderer::Device::trace_depth(FrameWork& work, zk_u32 depth, zk_u32 count) {
  PathQueue& queue = queues_[depth];
  PathQueue& next = queues_[depth + 1];
  const RayTracer::EventSink sort_event = [&work] { return work.timed(Stage::kReorderRays); };
  const RayTracer::Surfaces surfaces{positions_, uvs_, triangles_, spheres_, prim_material_,
                                     materials_, textures_, texels_};
  const RayTracer::Order order = depth > 0 ? secondary_order_ : RayTracer::Order::kAsGiven;
  if (work.masked)
    tracer_.enqueue_closest_masked(queue.rays, count, queue.hits, surfaces, work.timed(Stage::kIntersectClosest), order,
                                   sort_event);
  else
    tracer_.enqueue_closest(queue.rays, count, queue.hits, work.timed(Stage::kIntersectClosest), order, sort_event);
  const size_t children = work.children(depth);
  size_t chunk = children > 0 ? work.capacity / children : work.capacity;
  if (work.shadows_per_ray > 0) chunk = std::min(chunk, work.shadow_capacity / work.shadows_per_ray);
  ZK_ASSERT(chunk > 0, "a path queue smaller than one ray's children");
  for (zk_u32 first = 0; first < count; first += static_cast<zk_u32>(chunk)) {
    const zk_u32 end = static_cast<zk_u32>(std::min<size_t>(count, first + chunk));
    const DevQueueCounters zeros{};
    ZK_CL_CHECK(clEnqueueWriteBuffer(cl_.queue(), counters_.mem(), CL_FALSE, 0, sizeof zeros, &zeros, 0, nullptr,
                                     nullptr));
    shade_.set_args(first, end, queue.rays, queue.hits, queue.paths, work.frame, positions_, normals_, uvs_, tangents_, triangles_,
                    spheres_, prim_material_, tracer_.instance_buffer(), materials_, textures_, texels_, lights_, shadow_rays_, shadow_info_,
                    sums_, next.rays, next.paths, counters_, LocalMemory{(2 * shade_local_ + 1) * sizeof(cl_uint2)});
    shade_.run(cl_, end - first, shade_local_, work.timed(Stage::kShadeSurface));
    ++work.stats.shade_chunks;
    DevQueueCounters counts{};
    ZK_CL_CHECK(
        clEnqueueReadBuffer(cl_.queue(), counters_.mem(), CL_TRUE, 0, sizeof counts, &counts, 0, nullptr, nullptr));
    ZK_ASSERT(counts.shadow_rays <= work.shadow_capacity && counts.next_rays <= (end - first) * children,
              "a ray queue overflowed");
    if (counts.shadow_rays > 0) {
      if (work.passable_shadows)
        tracer_.enqueue_filtered(shadow_rays_, counts.shadow_rays, occluded_, shadow_info_,
                                 work.frame.shadow_mode == ZK_SHADOWS_FILTERED ? 1u : 0u, surfaces,
                                 work.timed(Stage::kIntersectAny), secondary_order_, sort_event);
      else
        tracer_.enqueue_occluded(shadow_rays_, counts.shadow_rays, occluded_, work.timed(Stage::kIntersectAny),
                                 secondary_order_, sort_event);
      accumulate_.set_args(counts.shadow_rays, shadow_info_, occluded_, sums_);
      accumulate_.run(cl_, counts.shadow_rays, 64, work.timed(Stage::kAccumulate));
    }
    work.stats.shadow_rays += counts.shadow_rays;
    if (counts.next_rays > 0) trace_depth(work, depth + 1, counts.next_rays);
  }
  if (depth > 0) work.stats.secondary_rays += count;
  work.stats.max_depth_reached = std::max(work.stats.max_depth_reached, static_cast<int>(depth));
}

void Renderer::set_lights(const std::vector<Light>& lights) {
  std::vector<DevLight> records = flatten_lights(lights, scene_path_);
  // The records are value-initialised, padding too: equal bytes are equal lights.
  if (records.size() != light_records_.size() ||
      std::memcmp(records.data(), light_records_.data(), records.size() * sizeof(DevLight)) != 0)
    reset_accumulation();
  light_records_ = std::move(records);
  for (const std::unique_ptr<Device>& d : devices_) d->lights_.upload(d->cl_, light_records_);
}

RayTracer::UpdateTimes Renderer::set_instances(const std::vector<Instance>& instances) {
  std::vector<InstancePlacement> placed;
  placed.reserve(instances.size() + 1);
  placed.push_back(InstancePlacement{});  // the static geometry, where it was baked
  for (const Instance& i : instances) {
    if (i.sub_scene + 1 >= tracer().sub_scene_count())
      throw Error("instance '" + i.name + "': sub-scene " + std::to_string(i.sub_scene) + " does not exist");
    if (i.material >= static_cast<int>(material_count_))
      throw Error("instance '" + i.name + "': material " + std::to_string(i.material) + " does not exist");
    placed.push_back({i.sub_scene + 1, i.world_from_object, i.material >= 0 ? static_cast<zk_u32>(i.material)
                                                                             : ZK_NO_MATERIAL});
  }
  const auto same = [](const InstancePlacement& a, const InstancePlacement& b) {
    return a.sub_scene == b.sub_scene && a.world_from_object == b.world_from_object && a.material == b.material;
  };
  if (!std::equal(placed.begin(), placed.end(), placements_.begin(), placements_.end(), same)) reset_accumulation();
  placements_ = placed;
  RayTracer::UpdateTimes times;
  for (const std::unique_ptr<Device>& d : devices_) {
    const RayTracer::UpdateTimes t = d->tracer_.set_instances(placed);
    times.tlas_ms += t.tlas_ms;
    times.upload_ms += t.upload_ms;
  }
  // Secondary rays leave surfaces this far: a scale-relative epsilon of the whole scene.
  const Bounds3& b = tracer().tlas().bounds;
  ray_epsilon_ = 1e-4f * std::max(1e-6f, b.empty() ? 0.0f : 0.5f * glm::length(b.extent()));
  return times;
}

Renderer::DeformTimes Renderer::update_sub_scenes(const std::vector<SubScene>& sub_scenes,
                                                  const std::vector<uint32_t>& which) {
  DeformTimes times;
  bool changed = false;
  for (const uint32_t s : which) {
    if (s >= sub_scenes.size() || s + 1 >= geometry_spans_.size())
      throw Error("deforming sub-scene " + std::to_string(s) + " does not exist");
    const SubScene& sub = sub_scenes[s];
    const GeometrySpan& span = geometry_spans_[s + 1];
    auto t0 = std::chrono::steady_clock::now();
    const SceneGeometry g = bake_geometry(sub.meshes, sub.spheres, scene_path_ + " (sub-scene '" + sub.name + "')");
    if (g.mesh.positions.size() != span.vertices || g.mesh.triangle_count() != span.triangles ||
        g.spheres.size() != span.spheres)
      throw Error(scene_path_ + ": deforming sub-scene '" + sub.name + "' changed its topology (" +
                  std::to_string(span.vertices) + " vertices, " + std::to_string(span.triangles) + " triangles, " +
                  std::to_string(span.spheres) + " spheres at first; now " + std::to_string(g.mesh.positions.size()) +
                  ", " + std::to_string(g.mesh.triangle_count()) + ", " + std::to_string(g.spheres.size()) + ")");
    std::vector<zk_f4> positions(span.vertices), normals(span.vertices);
    for (size_t v = 0; v < span.vertices; ++v) {
      const Vec3& p = g.mesh.positions[v];
      const Vec3& n = g.mesh.normals[v];
      positions[v] = {p.x, p.y, p.z, 0.0f};
      normals[v] = {n.x, n.y, n.z, 0.0f};
    }
    std::vector<zk_f4> spheres;
    for (const Sphere3& sp : g.spheres) spheres.push_back({sp.center.x, sp.center.y, sp.center.z, sp.radius});
    std::vector<zk_f4> records = positions;
    records.insert(records.end(), normals.begin(), normals.end());
    records.insert(records.end(), spheres.begin(), spheres.end());
    std::vector<zk_f4>& last = deformed_[s];
    const bool same = last.size() == records.size() &&
                      std::memcmp(last.data(), records.data(), records.size() * sizeof(zk_f4)) == 0;
    times.bake_ms += ms_since(t0);
    if (same) continue;
    last = std::move(records);
    changed = true;
    t0 = std::chrono::steady_clock::now();
    // At packet width 1 the program's traversal stack bounds the depth (RayTracer::replace_sub_scene).
    KdBuildOptions options;
    for (const std::unique_ptr<Device>& d : devices_)
      if (d->tracer_.kd_stack() > 0)
        options.max_depth = options.max_depth > 0 ? std::min(options.max_depth, d->tracer_.kd_stack() - 1)
                                                  : d->tracer_.kd_stack() - 1;
    const SubSceneAccel accel = build_sub_scene_accel(g.mesh, g.spheres, options);
    tree_stats_.at(s + 1) = accel.tree.stats;
    times.build_ms += ms_since(t0);
    for (const std::unique_ptr<Device>& d : devices_) {
      t0 = std::chrono::steady_clock::now();
      d->tracer_.replace_sub_scene(s + 1, accel);
      d->positions_.write_range(d->cl_, span.vertex_base, positions.data(), positions.size());
      d->normals_.write_range(d->cl_, span.vertex_base, normals.data(), normals.size());
      d->spheres_.write_range(d->cl_, span.sphere_base, spheres.data(), spheres.size());
      times.upload_ms += ms_since(t0);
    }
  }
  if (changed) reset_accumulation();
  return times;
}

const RayTracer& Renderer::tracer() const { return devices_.front()->tracer_; }

DevFrame Renderer::image_frame(const RenderSettings& settings) const {
  DevFrame frame = flatten_frame(settings, pinhole_from(camera_, settings.width, settings.height),
                                 static_cast<zk_u32>(light_records_.size()),
                                 static_cast<zk_u32>(tracer().instances().size()), ray_epsilon_);
  frame.spp = frame.first_sample = frame.jitter = 0;
  return frame;
}

std::vector<float> Renderer::render(const RenderSettings& settings, RenderStats* stats,
                                    const std::function<void(double)>& progress) {
  reset_accumulation();  // its sums are about to be this frame's
  return draw(settings, /*clear_sums=*/true, static_cast<zk_u32>(settings.samples_per_pixel), stats, progress);
}

std::vector<float> Renderer::accumulate(const RenderSettings& settings, RenderStats* stats) {
  ZK_ASSERT(settings.samples_per_pixel > 0, "render settings");
  // DevFrame is value-initialised with named padding: equal bytes are an equal frame. The
  // camera, the image size and every setting the stages read are in it; the lights and the
  // instances are compared where they are set.
  const DevFrame key = image_frame(settings);
  if (std::memcmp(&key, &accumulated_frame_, sizeof key) != 0) reset_accumulation();
  const zk_u32 first = accumulated_;
  if (static_cast<uint64_t>(first) + static_cast<uint64_t>(settings.samples_per_pixel) > INT_MAX)
    throw Error("progressive refinement: more than " + std::to_string(INT_MAX) + " samples per pixel");
  RenderSettings s = settings;
  s.first_sample = static_cast<int>(first);
  // Every sample jittered, the first too: which samples a frame draws must not change them,
  // so that N frames of one sample are one frame of N.
  s.jitter = true;
  const zk_u32 total = first + static_cast<zk_u32>(settings.samples_per_pixel);
  // Until the frame has drawn, the sums hold a part of it: a frame that throws restarts.
  reset_accumulation();
  std::vector<float> rgb = draw(s, /*clear_sums=*/first == 0, total, stats, {});
  accumulated_ = total;
  accumulated_frame_ = key;
  return rgb;
}

void Renderer::Device::prepare(FrameWork& work, const std::vector<zk_u32>& pixel_order, size_t memory_budget,
                               size_t batch_limit, bool clear_sums) {
  const DevFrame& frame = work.frame;
  const size_t pixels = pixel_order.size();
  const size_t spp = frame.spp;
  // Every depth's path queue holds Q rays; a chunk shaded at once fills at most the next
  // queue and the shadow queue (Q × shadow rays per ray). Q from the memory budget.
  const size_t budget = memory_budget > 0 ? memory_budget
                                          : std::min<size_t>(cl_.device().global_mem_bytes / 4,
                                                             cl_.device().max_alloc_bytes);
  const size_t depths = frame.max_depth + 1;
  const size_t fixed_bytes = 3 * pixels * sizeof(int64_t) + pixels * (sizeof(zk_u32) + sizeof(zk_f4)) +
                             sizeof(DevQueueCounters) + sizeof(DevRay) + sizeof(DevPathState) + sizeof(DevHit);
  const size_t queue_bytes_per_ray = depths * (sizeof(DevRay) + sizeof(DevPathState) + sizeof(DevHit)) +
                                     work.shadows_per_ray * (sizeof(DevRay) + sizeof(DevShadowInfo) + sizeof(zk_u32));
  const size_t most_children = std::max<size_t>(1, work.children(0));
  size_t capacity = budget > fixed_bytes ? std::min(kMaxBatchRays, (budget - fixed_bytes) / queue_bytes_per_ray) : 0;
  capacity = capacity / spp * spp;  // camera batches of whole pixels
  if (capacity < std::max(spp, most_children))
    throw Error("a device memory budget of " + std::to_string(budget) + " bytes holds no batch of " +
                std::to_string(frame.width) + "×" + std::to_string(frame.height) + " at " + std::to_string(spp) +
                " samples per pixel and depth " + std::to_string(frame.max_depth) + " (" + cl_.device().name + ")");
  // Shared batches (several devices) smaller still, but never below one chunk's needs.
  if (batch_limit < capacity)
    capacity = std::max(batch_limit / spp * spp, (std::max(spp, most_children) + spp - 1) / spp * spp);
  work.capacity = capacity;
  work.shadow_capacity = std::max<size_t>(1, capacity * work.shadows_per_ray);

  pixel_order_.upload(cl_, pixel_order);
  counters_.reserve(cl_, 1);
  sums_.reserve(cl_, 3 * pixels);
  image_.reserve(cl_, pixels);
  if (queues_.size() < depths + 1) queues_.resize(depths + 1);
  for (size_t d = 0; d <= depths; ++d) {  // the one past the deepest is never written
    const size_t n = d < depths ? capacity : 1;
    queues_[d].rays.reserve(cl_, n);
    queues_[d].paths.reserve(cl_, n);
    queues_[d].hits.reserve(cl_, n);
  }
  shadow_rays_.reserve(cl_, work.shadow_capacity);
  shadow_info_.reserve(cl_, work.shadow_capacity);
  occluded_.reserve(cl_, work.shadow_capacity);
  work.stats.queue_capacity = capacity;
  work.stats.queue_bytes = fixed_bytes + capacity * queue_bytes_per_ray;
  // Kept (progressive refinement) only for a frame of the same size: reserve then reallocates nothing.
  if (clear_sums) {
    clear_sums_.set_args(static_cast<zk_u32>(3 * pixels), sums_);
    clear_sums_.run(cl_, 3 * pixels, 64);
  }
}

void Renderer::Device::trace_batches(FrameWork& work, CameraRays& rays) {
  const DevFrame& frame = work.frame;
  const size_t spp = frame.spp;
  const size_t capacity = work.capacity;
  // Each batch is whole pixels (capacity is a multiple of spp): so is every batch's start.
  while (!rays.failed) {
    const size_t first = rays.next.fetch_add(capacity);
    if (first >= rays.total) break;
    const zk_u32 n = static_cast<zk_u32>(std::min(capacity, rays.total - first));
    generate_.set_args(pixel_order_, static_cast<zk_u32>(first / spp), n, frame, queues_[0].rays, queues_[0].paths);
    generate_.run(cl_, n, 64, work.timed(Stage::kGenerateCameraRays));
    work.stats.camera_rays += n;
    trace_depth(work, 0, n);
    ++work.stats.batches;
    rays.traced(n);
  }
}

float resolve_scale(uint32_t samples) { return 1.0f / (ZK_FIXED_ONE * static_cast<float>(samples)); }

std::vector<float> resolve_sums(const std::vector<int64_t>& sums, uint32_t samples) {
  const float scale = resolve_scale(samples);
  std::vector<float> rgb(sums.size());
  for (size_t i = 0; i < sums.size(); ++i) rgb[i] = static_cast<float>(sums[i]) * scale;
  return rgb;
}

std::vector<int64_t> Renderer::pixel_sums() const {
  const Device& d = *devices_.front();
  return d.sums_.size() > 0 ? d.sums_.download(d.cl_) : std::vector<int64_t>{};
}

std::vector<float> Renderer::draw(const RenderSettings& settings, bool clear_sums, zk_u32 resolve_samples,
                                  RenderStats* stats_out, const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const int width = settings.width, height = settings.height;
  ZK_ASSERT(width > 0 && height > 0 && settings.samples_per_pixel > 0 && settings.tile_size > 0, "render settings");
  const size_t pixels = static_cast<size_t>(width) * height;
  const size_t spp = static_cast<size_t>(settings.samples_per_pixel);
  if (pixels * spp >= (size_t(1) << 32)) throw Error("an image of " + std::to_string(pixels) + " pixels × " +
                                                     std::to_string(spp) + " samples is more rays than one frame numbers");

  const DevFrame frame = flatten_frame(settings, pinhole_from(camera_, width, height),
                                       static_cast<zk_u32>(light_records_.size()),
                                       static_cast<zk_u32>(tracer().instances().size()), ray_epsilon_);

  // Shadow rays a path ray may spawn: one per point light, its samples per area light.
  const size_t device_count = devices_.size();
  std::vector<FrameWork> works(device_count);
  for (FrameWork& work : works) {
    work.frame = frame;
    work.masked = has_mask_;
    work.passable_shadows = has_mask_ || (frame.shadow_mode == ZK_SHADOWS_FILTERED && has_transmission_);
    for (const DevLight& l : light_records_) work.shadows_per_ray += zk_light_shadow_rays(l, frame.area_samples);
  }
  const std::vector<zk_u32> pixel_order = tile_order(width, height, settings.tile_size);
  CameraRays rays;
  rays.total = pixels * spp;
  rays.progress = &progress;
  const size_t batch_limit =
      device_count > 1 ? std::max(kMinSharedBatchRays, rays.total / (kBatchesPerDevice * device_count)) : SIZE_MAX;

  // Device i's share of the frame. The first device's sums hold the frame's so far (kept
  // under progressive refinement); the others' start from zero every frame and are handed
  // back at its end, to be added into the first's.
  auto share = [&](size_t i) {
    Device& d = *devices_[i];
    FrameWork& work = works[i];
    d.secondary_order_ = secondary_order_;
    d.prepare(work, pixel_order, memory_budget_, batch_limit, clear_sums || i > 0);
    d.trace_batches(work, rays);
    if (i > 0 && work.stats.batches > 0) work.sums = d.sums_.download(d.cl_);
  };
  if (device_count == 1) {
    share(0);
  } else {
    // One host thread per device; the first error stops the others from taking batches and
    // is thrown once every thread has ended.
    std::exception_ptr error;
    std::mutex error_mutex;
    auto guarded = [&](size_t i) {
      try {
        share(i);
      } catch (...) {
        rays.failed = true;
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    };
    std::vector<std::thread> threads;
    try {
      for (size_t i = 1; i < device_count; ++i) threads.emplace_back(guarded, i);
    } catch (...) {  // no thread to be had: stop those that started
      rays.failed = true;
      for (std::thread& t : threads) t.join();
      throw;
    }
    guarded(0);
    for (std::thread& t : threads) t.join();
    if (error) std::rethrow_exception(error);
    // Integer sums: adding the devices' parts in any order gives what one device would hold.
    Device& first = *devices_.front();
    std::vector<int64_t> sums;
    for (FrameWork& work : works) {
      if (work.sums.empty()) continue;
      if (sums.empty()) sums = first.sums_.download(first.cl_);
      // Unsigned addition wraps as the devices' 64-bit atomics do.
      for (size_t j = 0; j < sums.size(); ++j)
        sums[j] = static_cast<int64_t>(static_cast<uint64_t>(sums[j]) + static_cast<uint64_t>(work.sums[j]));
      work.sums = {};
    }
    if (!sums.empty()) first.sums_.upload(first.cl_, sums);
  }
  Device& d = *devices_.front();
  d.resolve_.set_args(static_cast<zk_u32>(pixels), resolve_scale(resolve_samples), d.sums_, d.image_);
  d.resolve_.run(d.cl_, pixels, 64, works.front().timed(Stage::kResolve));
  const std::vector<zk_f4> image = d.image_.download(d.cl_);

  RenderStats stats;
  for (size_t i = 0; i < device_count; ++i) {
    RenderStats& s = works[i].stats;
    for (const auto& [stage, e] : works[i].events)
      if (e) s.stage_ms[static_cast<int>(stage)] += event_ms(e.get());
    DeviceShare part;
    part.name = devices_[i]->cl_.device().name;
    part.index = devices_[i]->cl_.device().index;
    part.batches = s.batches;
    part.camera_rays = s.camera_rays;
    for (int k = 0; k < kStageCount; ++k) {
      stats.stage_ms[k] += s.stage_ms[k];
      part.device_ms += s.stage_ms[k];
    }
    stats.camera_rays += s.camera_rays;
    stats.secondary_rays += s.secondary_rays;
    stats.shadow_rays += s.shadow_rays;
    stats.max_depth_reached = std::max(stats.max_depth_reached, s.max_depth_reached);
    stats.batches += s.batches;
    stats.shade_chunks += s.shade_chunks;
    stats.queue_bytes = std::max(stats.queue_bytes, s.queue_bytes);
    stats.queue_capacity = std::max(stats.queue_capacity, s.queue_capacity);
    stats.devices.push_back(part);
  }
  std::vector<float> rgb(3 * pixels);
  for (size_t i = 0; i < pixels; ++i) rgb[3 * i] = image[i].x, rgb[3 * i + 1] = image[i].y, rgb[3 * i + 2] = image[i].z;
  stats.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (stats_out) *stats_out = stats;
  return rgb;
}

}  // namespace zrak
