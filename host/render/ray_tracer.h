// zrak as an intersection engine: kd-trees on an OpenCL device, queried with batches of
// rays. This is the ray-query interface behind `zrak trace`, `zrak bench` and the renderer.
//
//   ClContext cl(select_device(""));
//   RayTracer tracer(cl, mesh, tree);
//   std::vector<DevHit> hits = tracer.closest(rays);       // t, id (ZK_MISS), u, v
//   std::vector<zk_u32> blocked = tracer.occluded(rays);   // 1 = something in [tmin, tmax]
//
// Moving content (docs/architecture.md, "Moving content"): sub-scenes with their own trees,
// placed by instances whose transforms change every frame; a hit's id is then its instance's
// id_base + the primitive's id in its sub-scene (instance_id_base()).
//
//   RayTracer tracer(cl, {build_sub_scene_accel(car), build_sub_scene_accel(wheel)});
//   tracer.set_instances({{0, body}, {1, wheel_fl}, {1, wheel_fr}, …});  // every frame
//
// Rays need 0 <= tmin (hits behind the origin are not searched) and a tmax that is a number
// (+inf allowed); upload_rays() throws zrak::Error naming the first ray that has not.
// For timing without transfers: upload_rays(), then run_closest()/run_occluded() return
// the seconds from enqueue to finish, then download_hits()/download_occluded().
//
// Ray order: with Order::kSorted a batch is first sorted on the device by its directions'
// octant and its origins' Morton code (kernels/stages/reorder_rays.cl), then traced in that
// order; every hit still lands at its ray's index and is the same bit for bit. It pays for
// incoherent batches (secondary and shadow rays), whose packets then hold rays running the
// same way from near places; camera rays in tile order are coherent already.
#pragma once

#include <functional>
#include <vector>

#include "host/accel/instances.h"
#include "host/accel/kdtree.h"
#include "host/cl/buffer.h"
#include "host/cl/context.h"
#include "host/cl/program.h"
#include "host/device/flatten.h"
#include "host/scene/mesh.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

class RayTracer {
 public:
  // packet_width: rays per work item (0: the device's default, see ClContext).
  RayTracer(ClContext& cl, const Mesh& mesh, const KdTree& tree, int packet_width = 0);
  // Over any primitives (flatten_primitives) and the tree built over them.
  RayTracer(ClContext& cl, const std::vector<DevPrimitive>& primitives, const KdTree& tree, int packet_width = 0);
  // Sub-scenes, uploaded once; place them with set_instances() before tracing. (The two
  // constructors above make one sub-scene under one identity instance.)
  RayTracer(ClContext& cl, const std::vector<SubSceneAccel>& sub_scenes, int packet_width = 0);
  int packet_width() const { return packet_width_; }
  // The program its kernels come from (the renderer takes its own from it too): at packet
  // width 1 (the GPU path) built for a kd-tree stack of the deepest sub-scene's depth + 1,
  // rounded up to 8 (few programs to build), elsewhere for any tree.
  Program& program() const { return program_; }
  int kd_stack() const { return kd_stack_; }

  // Rebuilds the top level over the instances and uploads it with the instance records.
  struct UpdateTimes {
    double tlas_ms = 0.0, upload_ms = 0.0;
  };
  UpdateTimes set_instances(const std::vector<InstancePlacement>& instances);
  const std::vector<DevInstance>& instances() const { return instance_records_; }

  // Geometry whose vertices move (docs/architecture.md, "Deforming sub-scenes"): sub-scene
  // `index` gets a new tree over new primitive records, the same primitives in number and
  // kind (triangles, spheres) as before. Its nodes and leaf records are rewritten where they
  // were when they fit there, else appended past every other sub-scene's (the buffers grow
  // with a device-side copy, 1.5× at a time, so a tree that keeps growing moves rarely), with
  // a quarter of slack for the next frames. Call set_instances() after it: the instance
  // records and the top level take the sub-scene's new place and bounds from there. At
  // packet width 1 the tree may be at most kd_stack() - 1 deep (build it with max_depth so);
  // a deeper one, or other counts, is an Error. Returns the upload's milliseconds.
  double replace_sub_scene(size_t index, const SubSceneAccel& accel);
  const ClBuffer<DevInstance>& instance_buffer() const { return instances_; }
  const Tlas& tlas() const { return tlas_; }
  const DevSubScenes::Span& sub_scene(size_t i) const { return sub_scenes_.spans.at(i); }
  size_t sub_scene_count() const { return sub_scenes_.spans.size(); }

  enum class Order { kAsGiven, kSorted };

  std::vector<DevHit> closest(const std::vector<DevRay>& rays, Order order = Order::kAsGiven);
  std::vector<zk_u32> occluded(const std::vector<DevRay>& rays, Order order = Order::kAsGiven);

  void upload_rays(const std::vector<DevRay>& rays);
  double run_closest(Order order = Order::kAsGiven);   // seconds, the sort included
  double run_occluded(Order order = Order::kAsGiven);  // seconds, the sort included
  std::vector<DevHit> download_hits();
  std::vector<zk_u32> download_occluded();

  // The same kernels on buffers the caller owns (the renderer's queues): enqueued, not
  // waited for; `done` (optional) receives the kernel's event, and `sort_event` (optional,
  // with Order::kSorted) hands out one event per kernel of the sort.
  using EventSink = std::function<cl_event*()>;
  void enqueue_closest(const ClBuffer<DevRay>& rays, zk_u32 count, ClBuffer<DevHit>& hits, cl_event* done,
                       Order order = Order::kAsGiven, const EventSink& sort_event = {});
  void enqueue_occluded(const ClBuffer<DevRay>& rays, zk_u32 count, ClBuffer<zk_u32>& occluded, cl_event* done,
                        Order order = Order::kAsGiven, const EventSink& sort_event = {});

  // The same for scenes with surfaces a ray may pass (kernels/stages/intersect_nonopaque.cl),
  // which also read the shading data: closest hits past alpha-MASK cut-outs; and shadow rays
  // past cut-outs and, with `transmission` 1 (filtered shadows), through transmitting
  // surfaces, each ray's shadow_info contribution scaled by the fraction that gets through.
  struct Surfaces {
    const ClBuffer<zk_f4>& positions;
    const ClBuffer<Vec2>& uvs;
    const ClBuffer<glm::uvec4>& triangles;
    const ClBuffer<zk_f4>& spheres;
    const ClBuffer<zk_u32>& prim_material;
    const ClBuffer<DevMaterial>& materials;
    const ClBuffer<DevTexture>& textures;
    const ClBuffer<float>& texels;
  };
  void enqueue_closest_masked(const ClBuffer<DevRay>& rays, zk_u32 count, ClBuffer<DevHit>& hits,
                              const Surfaces& surfaces, cl_event* done, Order order = Order::kAsGiven,
                              const EventSink& sort_event = {});
  void enqueue_filtered(const ClBuffer<DevRay>& rays, zk_u32 count, ClBuffer<zk_u32>& occluded,
                        ClBuffer<DevShadowInfo>& shadow_info, zk_u32 transmission, const Surfaces& surfaces,
                        cl_event* done, Order order = Order::kAsGiven, const EventSink& sort_event = {});

  // How full the packets were (CPU packet traversal; all zero at packet width 1): summed over
  // the launches since set_lane_stats(true), which zeroes them. Off by default (the counts
  // cost a few atomics per work item).
  struct LaneStats {
    uint64_t packets = 0, visits = 0, lanes = 0, alone = 0;  // alone: lanes finished one by one
    double occupancy(int width) const { return visits ? double(lanes) / (double(visits) * width) : 0.0; }
  };
  void set_lane_stats(bool on);
  LaneStats lane_stats() const;

  // The order the last sorted batch of `count` rays was traced in (tests).
  std::vector<zk_u32> sorted_order(zk_u32 count) const;

 private:
  ClContext& cl_;
  int packet_width_;
  int kd_stack_;
  Program& program_;
  Kernel closest_kernel_;
  Kernel any_kernel_;
  Kernel closest_masked_kernel_, filtered_kernel_;
  Kernel keys_kernel_, offsets_kernel_, scatter_kernel_;  // the ray sort
  ClBuffer<zk_u32> sort_counts_, order_;
  ClBuffer<uint16_t> sort_keys_;
  DevSubScenes sub_scenes_;                 // spans kept; nodes and leaves live on the device
  // replace_sub_scene(): the records each sub-scene's place holds, and the buffers' used ends.
  std::vector<uint32_t> node_room_, leaf_room_;
  size_t node_end_ = 0, leaf_end_ = 0;
  ClBuffer<DevKdNode> nodes_;               // every sub-scene's tree
  ClBuffer<DevPrimitive> leaf_primitives_;  // Wald records in leaf order (flatten_sub_scenes)
  std::vector<DevInstance> instance_records_;
  Tlas tlas_;
  ClBuffer<DevInstance> instances_;
  ClBuffer<DevTlasNode> tlas_nodes_;
  ClBuffer<DevRay> rays_;
  ClBuffer<DevHit> hits_;
  ClBuffer<zk_u32> occluded_;
  zk_u32 ray_count_ = 0;
  zk_u32 collect_stats_ = 0;
  ClBuffer<cl_ulong> lane_stats_;  // packets, visits, lanes, alone (intersect_*.cl)

  // Sorts rays[0 … count) into order_ (Order::kSorted) and returns 1, or returns 0.
  zk_u32 enqueue_sort(const ClBuffer<DevRay>& rays, zk_u32 count, Order order, const EventSink& event);
  // Seconds from enqueueing (what `enqueue` does) to the queue's finish.
  double finished_seconds(const std::function<void()>& enqueue) const;
  void launch(const Kernel& kernel, zk_u32 count, cl_event* done) const;
};

}  // namespace zrak
