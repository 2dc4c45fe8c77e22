// `zrak bench`: build time and ray throughput of zrak's kd-tree on an OpenCL device, with
// Embree 3's figures on the very same rays beside them when asked for (and compiled in).
//
//   zrak bench --mesh scenes/bunny/bun_zipper.ply --size 1024 --embree
//
// Ray sets (host/accel/ray_sets.h), all made from one pinhole camera framing the mesh:
//   primary  one closest-hit ray per pixel, size x size, every pixel counted (misses too)
//   shadow   one occlusion ray from each primary hit to bench_light_position()
//   incoh.   one closest-hit ray per primary hit, cosine-weighted about the normal
// Shadow and incoherent rays start from zrak's primary hits, so every engine traces
// identical rays. Each figure is the median of `runs` timed runs after one warm-up run;
// "±N%" says every run lay within N% of that median.
#pragma once

#include <string>
#include <vector>

#include "host/accel/kdtree.h"

namespace zrak {

struct BenchOptions {
  std::string mesh;    // any file load_mesh() reads
  int size = 1024;     // image width = height, in pixels
  bool embree = false; // also time Embree (when ZRAK_HAVE_EMBREE); otherwise zrak alone
  int runs = 5;        // timed runs per figure, after one warm-up
  std::string device;  // select_device() spec: "" (ZRAK_DEVICE, first GPU, first device), index or name
  KdBuildOptions kd;   // the tree's SAH constants, to tune them against measured rates
  bool sort_secondary = false;  // zrak sorts the shadow and incoherent rays (RayTracer::Order)
  bool shuffle = false;         // the shadow and incoherent rays in a random order
};

struct SceneBenchOptions {
  std::string scene;              // any file load_scene() reads
  std::vector<int> sizes{512, 1024};
  int depth = 5;
  int runs = 5;
  std::string device;
  bool sort = false;  // sort reflected/refracted and shadow queues first (Renderer::set_ray_order)
  std::string shadows;  // "filtered" or "opaque" ("": the scene's settings)
};

// The renderer's per-stage table for the thesis's three configurations (bench_scene.cpp).
int run_bench_scene(const SceneBenchOptions& options);

struct DemoBenchOptions {
  std::vector<std::string> demos;  // empty: all three
  std::vector<int> sizes{128, 256, 512, 1024};
  int frames = 3;                  // frames per timed run
  int runs = 3;
  std::string out_dir = "out/bench";
  std::string device;
};

// The thesis's FPS tables on the demo scenes (bench_demos.cpp).
int run_bench_demos(const DemoBenchOptions& options);

// Prints the bench table to stdout and returns the exit status (0). Errors (unreadable
// mesh, no device, bad options) are thrown as zrak::Error for the caller to print.
int run_bench(const BenchOptions& options);

}  // namespace zrak
