#include "host/render/ray_tracer.h"

#include <chrono>
#include <cmath>
#include <string>
#include <limits>

#include "host/device/flatten.h"
#include "host/core/timing.h"

namespace zrak {

namespace {

SubSceneAccel one_sub_scene(const std::vector<DevPrimitive>& primitives, const KdTree& tree) {
  SubSceneAccel a;
  a.primitives = primitives;
  a.tree = tree;
  // flatten_primitives puts the triangles first, then the spheres.
  for (const DevPrimitive& p : primitives) a.triangle_count += ZK_AS_U32(p.n.w) != ZK_PRIM_SPHERE ? 1 : 0;
  return a;
}

}  // namespace

RayTracer::RayTracer(ClContext& cl, const Mesh& mesh, const KdTree& tree, int packet_width)
    : RayTracer(cl, flatten_primitives(mesh), tree, packet_width) {}

RayTracer::RayTracer(ClContext& cl, const std::vector<DevPrimitive>& primitives, const KdTree& tree, int packet_width)
    : RayTracer(cl, std::vector<SubSceneAccel>{one_sub_scene(primitives, tree)}, packet_width) {
  set_instances({InstancePlacement{}});
}

RayTracer::RayTracer(ClContext& cl, const std::vector<SubSceneAccel>& sub_scenes, int packet_width)
    : cl_(cl),
      packet_width_(packet_width > 0 ? packet_width : cl.default_packet_width()),
      closest_kernel_(cl.program(packet_width_), "intersect_closest"),
      any_kernel_(cl.program(packet_width_), "intersect_any"),
      sub_scenes_(flatten_sub_scenes(sub_scenes)) {
  nodes_.upload(cl_, sub_scenes_.nodes);
  leaf_primitives_.upload(cl_, sub_scenes_.leaves);
  sub_scenes_.nodes = {};  // on the device now; the spans are what the host still needs
  sub_scenes_.leaves = {};
  set_instances({});
}

RayTracer::UpdateTimes RayTracer::set_instances(const std::vector<InstancePlacement>& instances) {
  UpdateTimes times;
  auto t0 = std::chrono::steady_clock::now();
  instance_records_ = flatten_instances(sub_scenes_, instances);
  std::vector<Bounds3> bounds;
  bounds.reserve(instances.size());
  for (const InstancePlacement& p : instances)
    bounds.push_back(transform_bounds(sub_scenes_.spans[p.sub_scene].bounds, p.world_from_object));
  tlas_ = build_tlas(bounds);
  times.tlas_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  instances_.upload(cl_, instance_records_);
  tlas_nodes_.upload(cl_, tlas_.nodes);
  times.upload_ms = ms_since(t0);
  return times;
}

void RayTracer::upload_rays(const std::vector<DevRay>& rays) {
  ZK_ASSERT(rays.size() <= std::numeric_limits<zk_u32>::max(), "more rays than a batch can index");
  // The traversal's contract (kdtree_traverse.cl): 0 <= tmin, tmax not NaN.
  for (size_t i = 0; i < rays.size(); ++i)
    if (!(rays[i].org_tmin.w >= 0.0f) || std::isnan(rays[i].dir_tmax.w))
      throw Error("ray " + std::to_string(i) + ": tmin " + std::to_string(rays[i].org_tmin.w) + ", tmax " +
                  std::to_string(rays[i].dir_tmax.w) + " (zrak traces rays with 0 <= tmin and a tmax that is a number)");
  ray_count_ = static_cast<zk_u32>(rays.size());
  rays_.upload(cl_, rays);
}

double RayTracer::run_closest() {
  hits_.reserve(cl_, ray_count_);
  closest_kernel_.set_args(rays_, hits_, ray_count_, tlas_nodes_, instances_, nodes_, leaf_primitives_);
  return run(closest_kernel_);
}

double RayTracer::run_occluded() {
  occluded_.reserve(cl_, ray_count_);
  any_kernel_.set_args(rays_, occluded_, ray_count_, tlas_nodes_, instances_, nodes_, leaf_primitives_);
  return run(any_kernel_);
}

void RayTracer::launch(const Kernel& kernel, zk_u32 count, cl_event* done) const {
  // One work item per packet; small work groups keep both kinds of device busy (a CPU
  // driver spreads groups over its cores, a GPU needs many warps).
  kernel.run(cl_, (count + packet_width_ - 1) / packet_width_, packet_width_ > 1 ? 8 : 64, done);
}

double RayTracer::run(const Kernel& kernel) const {
  const auto t0 = std::chrono::steady_clock::now();
  launch(kernel, ray_count_, nullptr);
  cl_.finish();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void RayTracer::enqueue_closest(const ClBuffer<DevRay>& rays, zk_u32 count, ClBuffer<DevHit>& hits, cl_event* done) {
  closest_kernel_.set_args(rays, hits, count, tlas_nodes_, instances_, nodes_, leaf_primitives_);
  launch(closest_kernel_, count, done);
}

void RayTracer::enqueue_occluded(const ClBuffer<DevRay>& rays, zk_u32 count, ClBuffer<zk_u32>& occluded,
                                 cl_event* done) {
  any_kernel_.set_args(rays, occluded, count, tlas_nodes_, instances_, nodes_, leaf_primitives_);
  launch(any_kernel_, count, done);
}

std::vector<DevHit> RayTracer::download_hits() { return hits_.download(cl_); }
std::vector<zk_u32> RayTracer::download_occluded() { return occluded_.download(cl_); }

std::vector<DevHit> RayTracer::closest(const std::vector<DevRay>& rays) {
  upload_rays(rays);
  run_closest();
  return download_hits();
}

std::vector<zk_u32> RayTracer::occluded(const std::vector<DevRay>& rays) {
  upload_rays(rays);
  run_occluded();
  return download_occluded();
}

}  // namespace zrak
