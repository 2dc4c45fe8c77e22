#include "host/render/renderer.h"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "host/core/check.h"
#include "host/device/flatten.h"
#include "host/render/ray_sets.h"

namespace zrak {
namespace {

// Camera rays per batch at most; fewer when the shadow queue would not fit the budget.
constexpr size_t kMaxBatchRays = size_t(1) << 18;  // a 1024² frame in 4 batches: a moving progress bar

zk_f4 f4(const Vec3& v, float w = 0.0f) { return {v.x, v.y, v.z, w}; }

std::vector<DevLight> flatten_lights(const std::vector<Light>& lights, const std::string& source) {
  std::vector<DevLight> out;
  for (const Light& l : lights) {
    DevLight d{};
    d.color = f4(l.color, ZK_AS_FLOAT(static_cast<zk_u32>(std::max(0, l.samples))));
    d.edge_u = f4(l.edge_u);
    d.edge_v = f4(l.edge_v);
    switch (l.type) {
      case LightType::kPoint: d.position = f4(l.position, ZK_AS_FLOAT(ZK_LIGHT_POINT)); break;
      case LightType::kRectangle: d.position = f4(l.position, ZK_AS_FLOAT(ZK_LIGHT_RECTANGLE)); break;
      case LightType::kSphere:
        d.position = f4(l.position, ZK_AS_FLOAT(ZK_LIGHT_SPHERE));
        d.edge_u = f4(Vec3(0.0f), l.radius);
        break;
      case LightType::kDisk:
        if (!(glm::length(l.normal) > 0.0f)) throw InputError(source, "light '" + l.name + "': a disk needs a normal");
        d.position = f4(l.position, ZK_AS_FLOAT(ZK_LIGHT_DISK));
        d.edge_u = f4(glm::normalize(l.normal), l.radius);
        break;
    }
    out.push_back(d);
  }
  return out;
}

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

}  // namespace

const char* stage_name(Stage s) {
  static const char* names[kStageCount] = {"generate_camera_rays", "intersect_closest", "shade_surface",
                                           "intersect_any",        "accumulate",        "resolve"};
  return names[static_cast<int>(s)];
}

Renderer::Renderer(ClContext& cl, const Scene& scene)
    : cl_(cl),
      camera_(scene.camera),
      light_records_(flatten_lights(scene.lights, scene.source)),
      geometry_(bake_scene_geometry(scene)),
      tree_(build_kdtree(geometry_.mesh, geometry_.spheres)),
      tracer_(cl, flatten_primitives(geometry_.mesh, geometry_.spheres), tree_),
      generate_(cl.program(), "generate_camera_rays"),
      shade_(cl.program(), "shade_surface"),
      accumulate_(cl.program(), "accumulate"),
      resolve_(cl.program(), "resolve") {
  if (geometry_.primitive_count() == 0) throw InputError(scene.source, "the scene has nothing to draw");
  ray_epsilon_ = 1e-4f * std::max(1e-6f, 0.5f * glm::length(tree_.bounds.extent()));

  // The shading data, indexed by primitive id as the kd-tree numbers them.
  const Mesh& m = geometry_.mesh;
  std::vector<zk_f4> p, n, s;
  for (const Vec3& v : m.positions) p.push_back(f4(v));
  for (const Vec3& v : m.normals) n.push_back(f4(v));
  for (const Sphere3& sp : geometry_.spheres) s.push_back(f4(sp.center, sp.radius));
  std::vector<Vec2> uv = m.uvs.empty() ? std::vector<Vec2>(m.positions.size(), Vec2(0.0f)) : m.uvs;
  std::vector<glm::uvec4> tris;
  for (const glm::uvec3& t : m.triangles) tris.emplace_back(t, 0u);
  positions_.upload(cl_, p);
  normals_.upload(cl_, n);
  spheres_.upload(cl_, s);
  uvs_.upload(cl_, uv);
  triangles_.upload(cl_, tris);
  prim_material_.upload(cl_, geometry_.material);
  materials_.upload(cl_, flatten_materials(scene.materials));
  const DevTextureSet textures = flatten_textures(scene.textures);
  textures_.upload(cl_, textures.descriptors);
  texels_.upload(cl_, textures.texels);
  lights_.upload(cl_, light_records_);
}

std::vector<float> Renderer::render(const RenderSettings& settings, RenderStats* stats_out,
                                    const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const int width = settings.width, height = settings.height;
  ZK_ASSERT(width > 0 && height > 0 && settings.samples_per_pixel > 0 && settings.tile_size > 0, "render settings");
  const size_t pixels = static_cast<size_t>(width) * height;
  const size_t spp = static_cast<size_t>(settings.samples_per_pixel);
  if (pixels * spp >= (size_t(1) << 32)) throw Error("an image of " + std::to_string(pixels) + " pixels × " +
                                                     std::to_string(spp) + " samples is more rays than one frame numbers");

  const PinholeCamera pin = pinhole_from(camera_, width, height);
  DevFrame frame{};
  frame.eye = f4(pin.eye);
  frame.forward = f4(pin.forward);
  frame.right = f4(pin.right);
  frame.up = f4(pin.up);
  frame.ambient = f4(settings.ambient);
  frame.background = f4(settings.background);
  frame.width = static_cast<zk_u32>(width);
  frame.height = static_cast<zk_u32>(height);
  frame.spp = static_cast<zk_u32>(spp);
  frame.seed = settings.seed;
  frame.light_count = static_cast<zk_u32>(light_records_.size());
  frame.area_samples = static_cast<zk_u32>(std::max(1, settings.area_light_samples));
  frame.triangle_count = static_cast<zk_u32>(geometry_.mesh.triangle_count());
  frame.ray_epsilon = ray_epsilon_;

  frame.max_depth = static_cast<zk_u32>(std::max(0, settings.max_depth));
  frame.glossy_samples = static_cast<zk_u32>(std::max(1, settings.glossy_samples));
  frame.min_weight = settings.min_weight;
  frame.first_sample = static_cast<zk_u32>(std::max(0, settings.first_sample));
  frame.jitter = settings.jitter || spp > 1 || settings.first_sample > 0 ? 1u : 0u;

  // Shadow rays a path ray may spawn: one per point light, its samples per area light.
  size_t shadows_per_ray = 0;
  for (const DevLight& l : light_records_) {
    const zk_u32 own = ZK_AS_U32(l.color.w);
    shadows_per_ray += ZK_AS_U32(l.position.w) == ZK_LIGHT_POINT ? 1 : (own > 0 ? own : frame.area_samples);
  }
  // Camera rays per batch: their queues (and the first bounce's) within a quarter of the
  // device's memory and its allocation limit. Deeper queues grow to what the rays need.
  const size_t budget = std::min<size_t>(cl_.device().global_mem_bytes / 4, cl_.device().max_alloc_bytes);
  const size_t path_bytes = sizeof(DevRay) + sizeof(DevPathState);
  const size_t bytes_per_ray = 2 * path_bytes + sizeof(DevHit) +
                               shadows_per_ray * (sizeof(DevRay) + sizeof(DevShadowInfo) + sizeof(zk_u32));
  const size_t first_children = frame.max_depth > 0 ? frame.glossy_samples + 1 : 0;
  size_t batch = std::min(kMaxBatchRays, budget / (bytes_per_ray + first_children * path_bytes));
  batch = std::max(spp, batch / spp * spp);  // whole pixels

  pixel_order_.upload(cl_, tile_order(width, height, settings.tile_size));
  counters_.reserve(cl_, 2);
  sums_.reserve(cl_, 3 * pixels);
  image_.reserve(cl_, pixels);
  const int64_t zero64 = 0;
  ZK_CL_CHECK(clEnqueueFillBuffer(cl_.queue(), sums_.mem(), &zero64, sizeof zero64, 0, 3 * pixels * sizeof(int64_t), 0,
                                  nullptr, nullptr));

  RenderStats stats;
  std::vector<std::pair<Stage, cl_event>> events;
  auto timed = [&](Stage s) {
    events.emplace_back(s, nullptr);
    return &events.back().second;
  };
  const size_t total = pixels * spp;
  for (size_t first = 0; first < total; first += batch) {
    const zk_u32 n = static_cast<zk_u32>(std::min(batch, total - first));
    int cur = 0;
    rays_[cur].reserve(cl_, n);
    paths_[cur].reserve(cl_, n);
    generate_.set_args(pixel_order_, static_cast<zk_u32>(first / spp), n, frame, rays_[cur], paths_[cur]);
    generate_.run(cl_, n, 64, timed(Stage::kGenerateCameraRays));
    stats.camera_rays += n;

    // Depth by depth: trace this queue, shade it (filling the shadow queue and the next).
    zk_u32 count = n;
    for (zk_u32 depth = 0; count > 0; ++depth) {
      const int next = 1 - cur;
      const size_t children = depth < frame.max_depth ? (depth == 0 ? first_children : 2) : 0;
      hits_.reserve(cl_, count);
      rays_[next].reserve(cl_, std::max<size_t>(1, count * children));
      paths_[next].reserve(cl_, std::max<size_t>(1, count * children));
      const size_t shadow_capacity = std::max<size_t>(1, count * shadows_per_ray);
      shadow_rays_.reserve(cl_, shadow_capacity);
      shadow_info_.reserve(cl_, shadow_capacity);
      occluded_.reserve(cl_, shadow_capacity);

      tracer_.enqueue_closest(rays_[cur], count, hits_, timed(Stage::kIntersectClosest));
      const zk_u32 zeros[2] = {0, 0};
      ZK_CL_CHECK(clEnqueueWriteBuffer(cl_.queue(), counters_.mem(), CL_FALSE, 0, sizeof zeros, zeros, 0, nullptr,
                                       nullptr));
      shade_.set_args(count, rays_[cur], hits_, paths_[cur], frame, positions_, normals_, uvs_, triangles_, spheres_,
                      prim_material_, materials_, textures_, texels_, lights_, shadow_rays_, shadow_info_, sums_,
                      rays_[next], paths_[next], counters_);
      shade_.run(cl_, count, 64, timed(Stage::kShadeSurface));
      zk_u32 counts[2] = {0, 0};
      ZK_CL_CHECK(clEnqueueReadBuffer(cl_.queue(), counters_.mem(), CL_TRUE, 0, sizeof counts, counts, 0, nullptr,
                                      nullptr));
      ZK_ASSERT(counts[0] <= shadow_capacity && counts[1] <= count * children, "a ray queue overflowed");
      if (counts[0] > 0) {
        tracer_.enqueue_occluded(shadow_rays_, counts[0], occluded_, timed(Stage::kIntersectAny));
        accumulate_.set_args(counts[0], shadow_info_, occluded_, sums_);
        accumulate_.run(cl_, counts[0], 64, timed(Stage::kAccumulate));
      }
      stats.shadow_rays += counts[0];
      if (depth > 0) stats.secondary_rays += count;
      stats.max_depth_reached = std::max(stats.max_depth_reached, static_cast<int>(depth));
      count = counts[1];
      cur = next;
    }
    ++stats.batches;
    if (progress) progress(static_cast<double>(first + n) / static_cast<double>(total));
  }
  resolve_.set_args(static_cast<zk_u32>(pixels), sums_, frame, image_);
  resolve_.run(cl_, pixels, 64, timed(Stage::kResolve));
  const std::vector<zk_f4> image = image_.download(cl_);

  for (auto& [stage, e] : events) {
    if (e == nullptr) continue;
    stats.stage_ms[static_cast<int>(stage)] += event_ms(e);
    clReleaseEvent(e);
  }
  std::vector<float> rgb(3 * pixels);
  for (size_t i = 0; i < pixels; ++i) rgb[3 * i] = image[i].x, rgb[3 * i + 1] = image[i].y, rgb[3 * i + 2] = image[i].z;
  stats.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (stats_out) *stats_out = stats;
  return rgb;
}

}  // namespace zrak
