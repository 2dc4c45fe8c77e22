#include "host/render/ray_tracer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <limits>

#include "host/device/flatten.h"
#include "host/core/check.h"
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

// The GPU path's traversal stack: the deepest tree's depth + 1 entries, rounded up to 8; 0 (any
// tree) on the CPU paths, whose packets keep their stack in cache anyway.
int kd_stack_for(const std::vector<SubSceneAccel>& sub_scenes, int packet_width) {
  if (packet_width != 1) return 0;
  int depth = 0;
  for (const SubSceneAccel& s : sub_scenes) depth = std::max(depth, s.tree.stats.depth);
  ZK_ASSERT(depth <= ZK_KD_MAX_DEPTH, "kd-tree deeper than the device traversal stack");
  return std::min(ZK_KD_MAX_DEPTH + 1, (depth + 1 + 7) / 8 * 8);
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
      kd_stack_(kd_stack_for(sub_scenes, packet_width_)),
      program_(cl.program(packet_width_, kd_stack_)),
      closest_kernel_(program_, "intersect_closest"),
      any_kernel_(program_, "intersect_any"),
      closest_masked_kernel_(program_, "intersect_closest_masked"),
      filtered_kernel_(program_, "intersect_filtered"),
      keys_kernel_(program_, "ray_keys"),
      offsets_kernel_(program_, "key_offsets"),
      scatter_kernel_(program_, "scatter_order"),
      sub_scenes_(layout_sub_scenes(sub_scenes)) {
  lane_stats_.upload(cl_, std::vector<cl_ulong>(4, 0));
  order_.reserve(cl_, 1);  // bound even when a batch is traced as given
  // Nodes and leaf records are written where they live: the host keeps only the spans.
  nodes_.write_mapped(cl_, sub_scenes_.node_count, [&](DevKdNode* nodes) {
    leaf_primitives_.write_mapped(cl_, sub_scenes_.leaf_count, [&](DevPrimitive* leaves) {
      write_sub_scene_records(sub_scenes, sub_scenes_, nodes, leaves);
    });
  });
  for (const SubSceneAccel& a : sub_scenes) {
    node_room_.push_back(static_cast<uint32_t>(a.tree.nodes.size()));
    leaf_room_.push_back(static_cast<uint32_t>(a.tree.leaf_primitives.size()));
  }
  node_end_ = sub_scenes_.node_count;
  leaf_end_ = sub_scenes_.leaf_count;
  set_instances({});
}

double RayTracer::replace_sub_scene(size_t index, const SubSceneAccel& accel) {
  const auto t0 = std::chrono::steady_clock::now();
  ZK_ASSERT(index < sub_scenes_.spans.size(), "replace_sub_scene: no such sub-scene");
  DevSubScenes::Span& span = sub_scenes_.spans[index];
  if (accel.primitive_count() != span.primitive_count || accel.triangle_count != span.triangle_count)
    throw Error("sub-scene " + std::to_string(index) + ": a deforming sub-scene keeps its primitives (" +
                std::to_string(span.triangle_count) + " triangles, " +
                std::to_string(span.primitive_count - span.triangle_count) + " spheres), got " +
                std::to_string(accel.triangle_count) + " and " +
                std::to_string(accel.primitive_count() - accel.triangle_count));
  if (kd_stack_ > 0 && accel.tree.stats.depth + 1 > kd_stack_)
    throw Error("sub-scene " + std::to_string(index) + ": its new kd-tree is " + std::to_string(accel.tree.stats.depth) +
                " deep, deeper than the traversal program's stack of " + std::to_string(kd_stack_));
  const size_t nodes = accel.tree.nodes.size(), leaves = accel.tree.leaf_primitives.size();
  if (static_cast<uint64_t>(node_end_) + nodes + nodes / 4 + 16 >= ZK_MISS ||
      static_cast<uint64_t>(leaf_end_) + leaves + leaves / 4 + 16 >= ZK_MISS)
    throw Error("the sub-scenes hold more nodes or leaf entries than 32-bit indices number");
  if (nodes > node_room_[index]) {  // moves to the end, with slack
    node_room_[index] = static_cast<uint32_t>(nodes + nodes / 4 + 16);
    span.node_base = static_cast<uint32_t>(node_end_);
    node_end_ += node_room_[index];
    nodes_.grow_preserving(cl_, node_end_);
  }
  if (leaves > leaf_room_[index]) {
    leaf_room_[index] = static_cast<uint32_t>(leaves + leaves / 4 + 16);
    span.leaf_base = static_cast<uint32_t>(leaf_end_);
    leaf_end_ += leaf_room_[index];
    leaf_primitives_.grow_preserving(cl_, leaf_end_);
  }
  span.bounds = accel.tree.bounds;
  nodes_.write_range(cl_, span.node_base, accel.tree.nodes.data(), nodes);
  std::vector<DevPrimitive> records(leaves);
  for (size_t i = 0; i < leaves; ++i) {
    const zk_u32 id = accel.tree.leaf_primitives[i];
    ZK_ASSERT(id < accel.primitives.size(), "a leaf entry past the sub-scene's primitives");
    records[i] = accel.primitives[id];
    records[i].b.w = ZK_AS_FLOAT(id);
  }
  leaf_primitives_.write_range(cl_, span.leaf_base, records.data(), leaves);
  return ms_since(t0);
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

double RayTracer::run_closest(Order order) {
  hits_.reserve(cl_, ray_count_);
  return finished_seconds([&] { enqueue_closest(rays_, ray_count_, hits_, nullptr, order); });
}

double RayTracer::run_occluded(Order order) {
  occluded_.reserve(cl_, ray_count_);
  return finished_seconds([&] { enqueue_occluded(rays_, ray_count_, occluded_, nullptr, order); });
}

double RayTracer::finished_seconds(const std::function<void()>& enqueue) const {
  const auto t0 = std::chrono::steady_clock::now();
  enqueue();
  cl_.finish();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

zk_u32 RayTracer::enqueue_sort(const ClBuffer<DevRay>& rays, zk_u32 count, Order order, const EventSink& event) {
  if (order != Order::kSorted || count < 2 * static_cast<zk_u32>(packet_width_)) return 0;
  auto next_event = [&]() -> cl_event* { return event ? event() : nullptr; };
  // The grid spans the scene's bounds (world space: where instanced rays start too).
  const Bounds3& b = tlas_.bounds;
  zk_f4 lo{0, 0, 0, 0}, inv_extent{0, 0, 0, 0};
  if (!b.empty()) {
    const Vec3 e = b.extent();
    lo = {b.min.x, b.min.y, b.min.z, 0.0f};
    inv_extent = {e.x > 0 ? 1.0f / e.x : 0.0f, e.y > 0 ? 1.0f / e.y : 0.0f, e.z > 0 ? 1.0f / e.z : 0.0f, 0.0f};
  }
  const zk_u32 blocks = (count + ZK_RAY_SORT_BLOCK - 1) / ZK_RAY_SORT_BLOCK;
  sort_keys_.reserve(cl_, count);
  order_.reserve(cl_, count);
  sort_counts_.reserve(cl_, static_cast<size_t>(blocks) * ZK_RAY_SORT_BINS);
  keys_kernel_.set_args(rays, count, lo, inv_extent, sort_keys_, sort_counts_, blocks);
  keys_kernel_.run(cl_, blocks, 1, next_event());
  offsets_kernel_.set_args(sort_counts_, blocks);
  offsets_kernel_.run(cl_, 1, 1, next_event());
  scatter_kernel_.set_args(sort_keys_, count, sort_counts_, blocks, order_);
  scatter_kernel_.run(cl_, blocks, 1, next_event());
  return 1;
}

void RayTracer::launch(const Kernel& kernel, zk_u32 count, cl_event* done) const {
  // One work item per packet; small work groups on a CPU (its driver spreads groups over its
  // cores), the device's own preference elsewhere (Kernel::local_size).
  kernel.run(cl_, (count + packet_width_ - 1) / packet_width_, kernel.local_size(cl_, packet_width_ > 1 ? 8 : 64), done);
}

void RayTracer::enqueue_closest(const ClBuffer<DevRay>& rays, zk_u32 count, ClBuffer<DevHit>& hits, cl_event* done,
                                Order order, const EventSink& sort_event) {
  const zk_u32 ordered = enqueue_sort(rays, count, order, sort_event);
  closest_kernel_.set_args(rays, hits, count, tlas_nodes_, instances_, nodes_, leaf_primitives_, ordered, order_,
                           collect_stats_, lane_stats_);
  launch(closest_kernel_, count, done);
}

void RayTracer::enqueue_occluded(const ClBuffer<DevRay>& rays, zk_u32 count, ClBuffer<zk_u32>& occluded,
                                 cl_event* done, Order order, const EventSink& sort_event) {
  const zk_u32 ordered = enqueue_sort(rays, count, order, sort_event);
  any_kernel_.set_args(rays, occluded, count, tlas_nodes_, instances_, nodes_, leaf_primitives_, ordered, order_,
                       collect_stats_, lane_stats_);
  launch(any_kernel_, count, done);
}

void RayTracer::enqueue_closest_masked(const ClBuffer<DevRay>& rays, zk_u32 count, ClBuffer<DevHit>& hits,
                                       const Surfaces& s, cl_event* done, Order order, const EventSink& sort_event) {
  const zk_u32 ordered = enqueue_sort(rays, count, order, sort_event);
  closest_masked_kernel_.set_args(rays, hits, count, tlas_nodes_, instances_, nodes_, leaf_primitives_, ordered, order_,
                                  collect_stats_, lane_stats_, s.positions, s.uvs, s.triangles, s.spheres,
                                  s.prim_material, s.materials, s.textures, s.texels,
                                  static_cast<zk_u32>(instance_records_.size()));
  launch(closest_masked_kernel_, count, done);
}

void RayTracer::enqueue_filtered(const ClBuffer<DevRay>& rays, zk_u32 count, ClBuffer<zk_u32>& occluded,
                                 ClBuffer<DevShadowInfo>& shadow_info, zk_u32 transmission, const Surfaces& s,
                                 cl_event* done, Order order, const EventSink& sort_event) {
  const zk_u32 ordered = enqueue_sort(rays, count, order, sort_event);
  filtered_kernel_.set_args(rays, occluded, count, tlas_nodes_, instances_, nodes_, leaf_primitives_, ordered, order_,
                            collect_stats_, lane_stats_, s.positions, s.uvs, s.triangles, s.spheres, s.prim_material,
                            s.materials, s.textures, s.texels, static_cast<zk_u32>(instance_records_.size()),
                            shadow_info, transmission);
  launch(filtered_kernel_, count, done);
}

void RayTracer::set_lane_stats(bool on) {
  collect_stats_ = on ? 1u : 0u;
  lane_stats_.upload(cl_, std::vector<cl_ulong>(4, 0));
}

RayTracer::LaneStats RayTracer::lane_stats() const {
  const std::vector<cl_ulong> c = lane_stats_.download(cl_);
  LaneStats s;
  s.packets = c[0], s.visits = c[1], s.lanes = c[2], s.alone = c[3];
  return s;
}

std::vector<zk_u32> RayTracer::sorted_order(zk_u32 count) const {
  ZK_ASSERT(count <= order_.size(), "sorted_order: more rays than the last sort had");
  std::vector<zk_u32> out(count);
  order_.download(cl_, out.data(), count);
  return out;
}

std::vector<DevHit> RayTracer::download_hits() { return hits_.download(cl_); }
std::vector<zk_u32> RayTracer::download_occluded() { return occluded_.download(cl_); }

std::vector<DevHit> RayTracer::closest(const std::vector<DevRay>& rays, Order order) {
  upload_rays(rays);
  run_closest(order);
  return download_hits();
}

std::vector<zk_u32> RayTracer::occluded(const std::vector<DevRay>& rays, Order order) {
  upload_rays(rays);
  run_occluded(order);
  return download_occluded();
}

}  // namespace zrak
