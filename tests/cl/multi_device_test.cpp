// One frame on two devices of one kind (docs/architecture.md, "Several devices"): the image
// must be the one-device image bit for bit — reflections, refraction, glossy cones, area
// lights, textures and instances; batches of the default size and many small ones (a small
// memory budget); progressive refinement over several frames; an error on one device is the
// frame's one error. CTest runs these under POCL_DEVICES="pthread pthread" (tests/CMakeLists.txt).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "host/core/check.h"
#include "host/render/renderer.h"
#include "host/scene/scene_file.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/render_scenes.h"

using namespace zrak;
using namespace zrak::test;

namespace {

size_t differing_floats(const std::vector<float>& a, const std::vector<float>& b) {
  REQUIRE(a.size() == b.size());
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) n += std::memcmp(&a[i], &b[i], sizeof(float)) != 0;
  return n;
}

bool both_took_batches(const RenderStats& st) {
  return st.devices.size() == 2 && st.devices[0].batches > 0 && st.devices[1].batches > 0;
}

// Which device takes which batch is the threads' race: up to five frames until both took
// some, every one of them the one-device image bit for bit.
void require_same_when_shared(Renderer& two, const RenderSettings& s, const std::vector<float>& one,
                              RenderStats* stats) {
  bool shared = false;
  for (int attempt = 0; attempt < 5 && !shared; ++attempt) {
    const std::vector<float> rgb = two.render(s, stats);
    REQUIRE(differing_floats(rgb, one) == 0);
    REQUIRE(stats->devices.size() == 2);
    CHECK(stats->devices[0].camera_rays + stats->devices[1].camera_rays ==
          size_t(s.width) * s.height * s.samples_per_pixel);
    CHECK(stats->devices[0].batches + stats->devices[1].batches == stats->batches);
    shared = both_took_batches(*stats);
  }
  INFO("device 0 took " << stats->devices[0].batches << " batches, device 1 " << stats->devices[1].batches);
  CHECK(shared);
}

}  // namespace

TEST_CASE("multi-device: devices are chosen by all, by a list, or one by one", "[cl][multi]") {
  const std::vector<DeviceInfo> all = list_devices();
  REQUIRE(all.size() >= 2);
  CHECK(select_devices("all").size() == all.size());
  CHECK(select_devices("ALL").size() == all.size());
  const std::vector<DeviceInfo> pair = select_devices(" 1 , 0 ");
  REQUIRE(pair.size() == 2);
  CHECK(pair[0].index == 1);
  CHECK(pair[1].index == 0);
  CHECK(select_devices("1").size() == 1);
  CHECK(select_devices("1").front().index == 1);
  CHECK(is_device_list("0,1"));
  CHECK(is_device_list("all"));
  CHECK_FALSE(is_device_list("1"));
  CHECK_FALSE(is_device_list("pthread"));
  CHECK_THROWS_WITH(select_devices("0,0"), Catch::Contains("--device '0,0': device 0 (") &&
                                               Catch::Contains("is named twice; found:"));
  CHECK_THROWS_WITH(select_devices("0,7"), Catch::Contains("--device '0,7': no device with index 7; found:"));
  CHECK_THROWS_WITH(select_devices("0,"), Catch::Contains("--device '0,': an empty item in the list"));
  CHECK_THROWS_WITH(select_devices("0,no-such-device-xyz"),
                    Catch::Contains("no device name contains 'no-such-device-xyz'; found:"));
  // What takes one device says so for a list, instead of finding no device named "0,1".
  CHECK_THROWS_WITH(select_device("0,1"), Catch::Contains("--device '0,1': this runs on one device"));
  CHECK_THROWS_WITH(select_device("all"), Catch::Contains("this runs on one device"));

  // ZRAK_DEVICE reads the same way, and names itself in messages.
  const char* before = std::getenv("ZRAK_DEVICE");
  const std::string saved = before ? before : "";
  setenv("ZRAK_DEVICE", "1,0", 1);
  const std::vector<DeviceInfo> from_env = select_devices("");
  setenv("ZRAK_DEVICE", "0,0", 1);
  std::string env_error;
  try {
    select_devices("");
  } catch (const Error& e) {
    env_error = e.what();
  }
  if (before) setenv("ZRAK_DEVICE", saved.c_str(), 1);
  else unsetenv("ZRAK_DEVICE");
  REQUIRE(from_env.size() == 2);
  CHECK(from_env[0].index == 1);
  CHECK(env_error.find("ZRAK_DEVICE '0,0': device 0 (") != std::string::npos);
}

TEST_CASE("multi-device: two devices draw the one-device image bit for bit", "[cl][multi]") {
  const ClContexts& devices = test_two_cl_contexts();
  // The showcase: a glossy teapot (cones of rays), a glass sphere (refraction, absorption), a
  // mirror ball, a textured floor, a rectangle light. Instances: two sub-scenes placed
  // several times, rotated and scaled, material overrides, glass.
  for (const char* path : {ZRAK_SOURCE_DIR "/scenes/showcase/showcase.json",
                           ZRAK_SOURCE_DIR "/scenes/instances/instances.json"}) {
    CAPTURE(path);
    const Scene scene = load_scene(path);
    RenderSettings s = scene.settings;
    s.width = 48;
    s.height = 40;
    s.samples_per_pixel = 2;
    s.area_light_samples = 4;
    s.glossy_samples = 4;
    RenderStats one_stats;
    const std::vector<float> one = Renderer(devices.front(), scene).render(s, &one_stats);
    REQUIRE(one_stats.devices.size() == 1);
    CHECK(one_stats.devices[0].camera_rays == one_stats.camera_rays);

    Renderer two(devices.get(), scene);
    REQUIRE(two.device_count() == 2);
    RenderStats stats;
    SECTION("batches of the default size") {
      require_same_when_shared(two, s, one, &stats);
      CHECK(stats.secondary_rays == one_stats.secondary_rays);
      CHECK(stats.shadow_rays == one_stats.shadow_rays);
    }
    SECTION("a small memory budget: many small batches") {
      const size_t budget = 256 * 1024;
      two.set_memory_budget(budget);
      require_same_when_shared(two, s, one, &stats);
      CHECK(stats.batches > 8);
      CHECK(stats.queue_bytes <= budget);
      CHECK(stats.secondary_rays == one_stats.secondary_rays);
    }
  }
}

TEST_CASE("multi-device: progressive refinement on two devices is the one-device refinement", "[cl][multi]") {
  const ClContexts& devices = test_two_cl_contexts();
  Scene scene = load_scene(ZRAK_SOURCE_DIR "/scenes/instances/instances.json");
  RenderSettings s = scene.settings;
  s.width = 40;
  s.height = 24;
  s.samples_per_pixel = 1;
  s.area_light_samples = 2;
  s.glossy_samples = 2;
  Renderer one(devices.front(), scene);
  Renderer two(devices.get(), scene);
  two.set_memory_budget(160 * 1024);  // many batches, so that both devices take some
  bool shared = false;
  for (int f = 0; f < 4; ++f) {
    CAPTURE(f);
    RenderStats stats;
    const std::vector<float> a = one.accumulate(s);
    const std::vector<float> b = two.accumulate(s, &stats);
    REQUIRE(two.accumulated_samples() == f + 1);
    REQUIRE(differing_floats(a, b) == 0);
    shared = shared || both_took_batches(stats);
  }
  CHECK(shared);
  // The four frames are one frame of four jittered samples (on one device; "Determinism").
  RenderSettings four = s;
  four.samples_per_pixel = 4;
  four.jitter = true;
  CHECK(differing_floats(two.accumulate(s), one.accumulate(s)) == 0);
  CHECK(differing_floats(Renderer(devices.front(), scene).render(four), [&] {
          Renderer fresh(devices.get(), scene);
          fresh.set_memory_budget(160 * 1024);
          std::vector<float> rgb;
          for (int f = 0; f < 4; ++f) rgb = fresh.accumulate(s);
          return rgb;
        }()) == 0);
  // A camera move restarts both alike.
  scene.camera.position.x += 0.5f;
  one.set_camera(scene.camera);
  two.set_camera(scene.camera);
  CHECK(differing_floats(one.accumulate(s), two.accumulate(s)) == 0);
  CHECK(two.accumulated_samples() == 1);
}

TEST_CASE("multi-device: an error on one device is the frame's one error", "[cl][multi]") {
  const ClContexts& devices = test_two_cl_contexts();
  // The second device as a small one: 16 KiB buffers at most holds the scene but not a
  // 64×64 frame's pixel sums, so its thread fails while the first device traces.
  DeviceInfo small_info = devices.get()[1]->device();
  small_info.max_alloc_bytes = 16 * 1024;
  small_info.global_mem_bytes = 64 * 1024;
  ClContext small(small_info);
  Scene scene;
  scene.materials.push_back(phong_material(Vec3(0.8f), 0.9f, 0.3f, 20.0f));
  scene.meshes.push_back(floor_quad(3.0f, 1));
  Light light;
  light.position = {0.5f, 3, 0.5f};
  scene.lights.push_back(light);
  scene.camera.position = {0, 4, 0.0001f};
  scene.camera.forward = {0, -1, 0};
  scene.camera.up = {0, 0, -1};
  RenderSettings s;
  s.width = s.height = 64;
  s.max_depth = 0;  // a path ray has no children: batches of a few rays fit a tiny budget
  Renderer mixed({&devices.front(), &small}, scene);
  for (int attempt = 0; attempt < 2; ++attempt) {  // and again: nothing is left waiting
    CHECK_THROWS_WITH(mixed.render(s), Catch::Contains("a device memory budget of 16384 bytes holds no batch of 64×64") &&
                                           Catch::Contains(small_info.name));
    CHECK_THROWS_WITH(mixed.accumulate(s), Catch::Contains("holds no batch"));
    CHECK(mixed.accumulated_samples() == 0);
  }
  // A frame that fits both is drawn, the same as on the first device alone.
  s.width = s.height = 16;
  mixed.set_memory_budget(15 * 1024);
  CHECK(differing_floats(mixed.render(s), Renderer(devices.front(), scene).render(s)) == 0);
}

// Devices of unlike arithmetic: Oclgrind (a simulator computing in the host's libm and
// LLVM's interpreter) beside PoCL (SLEEF's vectorised builtins). Their images differ in the
// last bits (measured: 16² Cornell box, 43 % of the pixels differ, by at most 1.2e-6), so the
// shared frame is held to a tolerance, not to bit identity. CTest runs this only where
// Oclgrind is installed, with an ICD list of both (tests/CMakeLists.txt).
TEST_CASE("multi-device: unlike devices (Oclgrind beside PoCL) share a frame within a tolerance",
          "[cl][multi][oclgrind]") {
  const std::vector<DeviceInfo> all = list_devices();
  const DeviceInfo* oclgrind = nullptr;
  const DeviceInfo* pocl = nullptr;
  for (const DeviceInfo& d : all) {
    if (d.is_simulator() && !oclgrind) oclgrind = &d;
    if (d.platform_name.find("Portable Computing Language") != std::string::npos && !pocl) pocl = &d;
  }
  REQUIRE(oclgrind != nullptr);
  REQUIRE(pocl != nullptr);
  ClContexts devices({*pocl, *oclgrind});  // PoCL first: it resolves, on the calling thread
  const Scene scene = load_scene(ZRAK_SOURCE_DIR "/scenes/cornell_spheres.json");
  RenderSettings s = scene.settings;
  s.width = s.height = 16;
  s.samples_per_pixel = 1;
  const std::vector<float> reference = Renderer(devices.front(), scene).render(s);
  const std::vector<float> simulated = Renderer(*devices.get()[1], scene).render(s);

  // Every channel within 1e-4 of PoCL's but for 1 % of them (a ray that grazes an edge may
  // take another path), and a mean difference below 1e-5.
  auto within_tolerance = [&](const std::vector<float>& rgb) {
    REQUIRE(rgb.size() == reference.size());
    size_t far = 0;
    double sum = 0.0, most = 0.0;
    for (size_t i = 0; i < rgb.size(); ++i) {
      const double d = std::fabs(double(rgb[i]) - double(reference[i]));
      far += d > 1e-4;
      sum += d;
      most = std::max(most, d);
    }
    INFO("largest difference " << most << ", mean " << sum / rgb.size() << ", " << far << " of " << rgb.size()
                               << " channels beyond 1e-4");
    CHECK(far <= rgb.size() / 100);
    CHECK(sum / rgb.size() < 1e-5);
  };
  within_tolerance(simulated);

  Renderer two(devices.get(), scene);
  two.set_memory_budget(48 * 1024);  // batches of a few dozen rays
  RenderStats stats;
  const std::vector<float> shared = two.render(s, &stats);
  within_tolerance(shared);
  REQUIRE(stats.devices.size() == 2);
  INFO("PoCL took " << stats.devices[0].batches << " batches, Oclgrind " << stats.devices[1].batches);
  CHECK(stats.devices[0].camera_rays + stats.devices[1].camera_rays == size_t(s.width) * s.height);
  // The simulator is some hundred times slower: it takes fewer batches.
  CHECK(stats.devices[1].batches < stats.devices[0].batches);
}
