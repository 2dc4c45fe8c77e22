// Any OpenCL device (docs/architecture.md, "Any OpenCL device"): what a device must have is
// checked before any kernel is built, and the pixel sums take 32-bit atomic pairs where 64-bit
// atomics are missing — the same sums, so the same image, bit for bit.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <random>
#include <string>

#include "host/cl/kernel_source.h"
#include "host/cl/program.h"
#include "host/core/check.h"
#include "host/render/renderer.h"
#include "host/scene/scene_file.h"
#include "host/accel/instances.h"
#include "host/render/ray_tracer.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/test_meshes.h"

using namespace zrak;

namespace {

struct ScopedEnv {
  std::string name;
  ScopedEnv(const char* n, const std::string& value) : name(n) { setenv(n, value.c_str(), 1); }
  ~ScopedEnv() { unsetenv(name.c_str()); }
};

std::string message_of(const DeviceInfo& d) {
  try {
    require_capabilities(d);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("device capabilities: the test device has them all", "[cl]") {
  const DeviceInfo& d = test_cl_context().device();
  CHECK(missing_capabilities(d).empty());
  CHECK(message_of(d).empty());
}

TEST_CASE("device capabilities: one message names the device and all it lacks", "[cl]") {
  DeviceInfo d = test_cl_context().device();
  d.c_version = "OpenCL C 1.1 Ancient";
  d.compiler_available = false;
  d.fp_config &= ~static_cast<cl_device_fp_config>(CL_FP_INF_NAN);
  d.max_parameter_bytes = 256;  // an embedded-profile minimum
  d.local_mem_bytes = 1024;
  const std::vector<std::string> lacks = missing_capabilities(d);
  CHECK(lacks.size() == 5);
  const std::string m = message_of(d);
  INFO(m);
  CHECK(m.rfind("device " + d.summary() + " cannot run zrak's kernels: it lacks ", 0) == 0);
  CHECK(m.find("an OpenCL C compiler") != std::string::npos);
  CHECK(m.find("OpenCL C 1.2 (it has OpenCL C 1.1 Ancient)") != std::string::npos);
  CHECK(m.find("IEEE infinities and NaNs") != std::string::npos);
  CHECK(m.find("bytes of kernel arguments (it takes 256)") != std::string::npos);
  CHECK(m.find("bytes of local memory (it has 1024)") != std::string::npos);
  CHECK(m.find('\n') == std::string::npos);
  // Before any kernel build: making a context on it fails with that message.
  CHECK_THROWS_WITH(ClContext(d), m);

  DeviceInfo no_version = test_cl_context().device();
  no_version.c_version = "";
  CHECK(message_of(no_version).find("OpenCL C 1.2 (it has none)") != std::string::npos);
  DeviceInfo newer = test_cl_context().device();
  newer.c_version = "OpenCL C 3.0 CUDA";
  CHECK(missing_capabilities(newer).empty());
}

TEST_CASE("device capabilities: 64-bit atomics are not required, and ZRAK_NO_INT64_ATOMICS picks the pair path",
          "[cl]") {
  DeviceInfo d = test_cl_context().device();
  d.extensions = "cl_khr_byte_addressable_store cl_khr_global_int32_base_atomics";
  CHECK(missing_capabilities(d).empty());
  CHECK_FALSE(d.use_int64_atomics());
  CHECK(kernel_build_options(d, 1).find("-DZK_INT64_ATOMICS=0") != std::string::npos);
  d.extensions += " cl_khr_int64_base_atomics";
  CHECK(d.use_int64_atomics());
  CHECK(kernel_build_options(d, 1).find("-DZK_INT64_ATOMICS=1") != std::string::npos);
  ScopedEnv off("ZRAK_NO_INT64_ATOMICS", "1");
  CHECK_FALSE(d.use_int64_atomics());
}

TEST_CASE("pixel sums: 64-bit atomics and 32-bit pairs add to the host's sums, carries and all", "[cl]") {
  // 200 000 additions into 7 sums, so every sum's low word wraps many times, with values from
  // 0 to 2^40, some negative, some of them crossing the carry on their own.
  std::mt19937_64 rng(12);
  const zk_u32 count = 200000, sums = 7;
  std::vector<int64_t> values(count), expected(sums, 0);
  std::vector<zk_u32> targets(count);
  for (zk_u32 i = 0; i < count; ++i) {
    values[i] = static_cast<int64_t>(rng() % (uint64_t(1) << 40)) - (i % 9 == 0 ? int64_t(1) << 39 : 0);
    if (i % 13 == 0) values[i] = 0xFFFFFFFFll;
    targets[i] = static_cast<zk_u32>(rng() % sums);
    expected[targets[i]] += values[i];
  }
  for (const char* path : {"0", "1"}) {
    ScopedEnv env("ZRAK_NO_INT64_ATOMICS", path);
    ClContext cl(test_cl_context().device());  // programs are per context: built with this setting
    ClBuffer<int64_t> v, s;
    ClBuffer<zk_u32> t;
    v.upload(cl, values);
    t.upload(cl, targets);
    s.upload(cl, std::vector<int64_t>(sums, 0));
    Kernel k(cl.program(), "add_sums");
    k.set_args(count, v, t, s);
    k.run(cl, count, 64);
    CAPTURE(path);
    CHECK(s.download(cl) == expected);
  }
}

TEST_CASE("renderer: without 64-bit atomics the same image bit for bit", "[cl]") {
  // Everything that adds to pixel sums: the background, ambient terms, shadow rays of point
  // and area lights through mirrors, glass and glossy cones, instances; both packet widths.
  const std::string path = std::string(ZRAK_SOURCE_DIR) + "/tests/data/oclgrind/features.json";
  const Scene scene = load_scene(path);
  RenderSettings s = scene.settings;
  s.width = s.height = 48;
  s.samples_per_pixel = 2;
  for (int width : {1, 16}) {
    const std::vector<float> with = Renderer(test_cl_context(), scene, width).render(s);
    ScopedEnv env("ZRAK_NO_INT64_ATOMICS", "1");
    ClContext cl(test_cl_context().device());
    const std::vector<float> without = Renderer(cl, scene, width).render(s);
    CAPTURE(width);
    CHECK(without == with);
  }
}

TEST_CASE("renderer: the GPU path's work-group queue slots give the same image at any group size", "[cl]") {
  // Packet width 1 is the GPU path: shade_surface takes each work-group's queue slots with one
  // atomic add per queue after a prefix sum in local memory. Groups of 1 (no scan), an odd 7,
  // and the 256 at most, against the default and against the CPU path's per-ray atomics.
  const std::string path = std::string(ZRAK_SOURCE_DIR) + "/tests/data/oclgrind/features.json";
  const Scene scene = load_scene(path);
  RenderSettings s = scene.settings;
  s.width = 40, s.height = 24;
  s.samples_per_pixel = 2;
  const std::vector<float> per_ray = Renderer(test_cl_context(), scene, 16).render(s);
  const std::vector<float> gpu = Renderer(test_cl_context(), scene, 1).render(s);
  CHECK(gpu == per_ray);
  for (const char* n : {"1", "7", "256"}) {
    ScopedEnv env("ZRAK_LOCAL_SIZE", n);
    CAPTURE(n);
    CHECK(Renderer(test_cl_context(), scene, 1).render(s) == gpu);
  }
  ScopedEnv bad("ZRAK_LOCAL_SIZE", "300");
  CHECK_THROWS_WITH(Renderer(test_cl_context(), scene, 1), Catch::Contains("ZRAK_LOCAL_SIZE='300': expected"));
}

TEST_CASE("ray tracer: the GPU path's traversal stack is sized from the deepest tree", "[cl]") {
  // Two sub-scenes of different depths: the stack fits the deeper one (depth + 1, rounded up
  // to 8) at width 1, and stays ZK_KD_MAX_DEPTH + 1 (0: the default) for the CPU packets; the
  // hits are the same either way, and the same as a brute-force search.
  const Mesh soup = test::random_soup(3000, 5), few = test::random_soup(12, 6);
  const std::vector<SubSceneAccel> subs = {build_sub_scene_accel(soup), build_sub_scene_accel(few)};
  const int depth = std::max(subs[0].tree.stats.depth, subs[1].tree.stats.depth);
  RayTracer gpu(test_cl_context(), subs, 1), cpu(test_cl_context(), subs, 16);
  gpu.set_instances({InstancePlacement{}});
  cpu.set_instances({InstancePlacement{}});
  CAPTURE(depth);
  CHECK(gpu.kd_stack() == (depth + 1 + 7) / 8 * 8);
  CHECK(gpu.kd_stack() >= depth + 1);
  CHECK(gpu.kd_stack() < ZK_KD_MAX_DEPTH + 1);
  CHECK(cpu.kd_stack() == 0);
  const std::vector<DevRay> rays = test::random_rays(soup, 4000, 9);
  const std::vector<DevHit> a = gpu.closest(rays), b = cpu.closest(rays);
  REQUIRE(a.size() == b.size());
  size_t hits = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    CAPTURE(i);
    CHECK(a[i].id == b[i].id);
    CHECK(a[i].t == b[i].t);
    hits += a[i].id != ZK_MISS;
  }
  CHECK(hits > rays.size() / 4);
  CHECK(gpu.occluded(rays) == cpu.occluded(rays));
}
