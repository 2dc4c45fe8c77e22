// `zrak bench --scene FILE|demo:NAME`: the renderer's stages on a whole scene, the thesis's three
// configurations (point light; area light with 16 samples; point light with 4× anti-aliasing)
// at each size: frame time, and per stage its device time, rays and Mrays/s.
#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "demos/common/demo.h"
#include "host/cl/context.h"
#include "host/core/check.h"
#include "host/render/renderer.h"
#include "host/scene/scene_file.h"
#include "tools/zrak/bench.h"
#include "tools/zrak/bench_stats.h"
#include "tools/zrak/device_shares.h"

namespace zrak {
namespace {

struct Config {
  const char* label;
  bool point_lights;  // area lights become point lights at their centres
  int area_samples;   // shadow rays per area light
  int spp;
};

constexpr Config kConfigs[] = {
    {"point light", true, 1, 1},
    {"area light, 16 samples", false, 16, 1},
    {"point light, 4x anti-aliasing", true, 1, 4},
};

Scene with_lights_of(const Scene& scene, const Config& c) {
  Scene out = scene;
  for (Light& l : out.lights) {
    if (c.point_lights) {
      l.type = LightType::kPoint;
      l.samples = 1;
    } else if (l.type != LightType::kPoint) {
      l.samples = c.area_samples;
    }
  }
  return out;
}

bool has_area_light(const Scene& scene) {
  for (const Light& l : scene.lights)
    if (l.type != LightType::kPoint) return true;
  return false;
}

// The rays a stage handles in one frame.
size_t stage_rays(Stage s, const RenderStats& st, size_t pixels) {
  switch (s) {
    case Stage::kGenerateCameraRays: return st.camera_rays;
    case Stage::kIntersectClosest:
    case Stage::kShadeSurface: return st.camera_rays + st.secondary_rays;
    case Stage::kIntersectAny:
    case Stage::kAccumulate: return st.shadow_rays;
    case Stage::kResolve: return pixels;
    case Stage::kReorderRays: return st.secondary_rays + st.shadow_rays;
  }
  return 0;
}

void bench_config(const ClContexts& devices, const Scene& base, const Config& c, int size,
                  const SceneBenchOptions& o) {
  const Scene scene = with_lights_of(base, c);
  Renderer renderer(devices.get(), scene);
  renderer.set_ray_order(o.sort ? RayTracer::Order::kSorted : RayTracer::Order::kAsGiven);
  RenderSettings s = scene.settings;
  s.width = s.height = size;
  s.samples_per_pixel = c.spp;
  s.area_light_samples = c.area_samples;
  s.max_depth = o.depth;
  if (!o.shadows.empty()) s.shadows = o.shadows == "opaque" ? ShadowMode::kOpaque : ShadowMode::kFiltered;
  RenderStats stats;
  std::array<std::vector<double>, kStageCount> stage_runs;
  std::vector<DeviceShare> shares;  // over the timed runs and the warm-up
  const Summary frame = measure(o.runs, [&] {
    renderer.render(s, &stats);
    cli::add_shares(shares, stats.devices);
    for (int i = 0; i < kStageCount; ++i) stage_runs[i].push_back(stats.stage_ms[i]);
    return stats.total_ms;
  });
  const size_t pixels = static_cast<size_t>(size) * size;
  const size_t rays = stats.camera_rays + stats.secondary_rays + stats.shadow_rays;
  std::printf("\n%d×%d, %s, depth %d: frame %s ms (%.2f FPS), %.2f Mrays/s over the frame (%zu rays)\n", size, size,
              c.label, o.depth, format_summary(frame).c_str(), 1e3 / frame.median,
              rays / frame.median * 1e-3, rays);
  std::printf("  %-22s %14s %11s %9s %6s\n", "stage", "device ms", "rays", "Mrays/s", "share");
  double device_total = 0.0;
  std::array<Summary, kStageCount> per_stage;
  for (int i = 0; i < kStageCount; ++i) {
    std::vector<double>& v = stage_runs[i];
    v.erase(v.begin());  // the warm-up
    per_stage[i] = summarize(v);
    device_total += per_stage[i].median;
  }
  for (int i = 0; i < kStageCount; ++i) {
    const Stage st = static_cast<Stage>(i);
    if (st == Stage::kReorderRays && !o.sort) continue;  // not run
    const size_t n = stage_rays(st, stats, pixels);
    std::printf("  %-22s %14s %11zu %9.2f %5.1f%%\n", stage_name(st), format_summary(per_stage[i]).c_str(), n,
                per_stage[i].median > 0 ? n / per_stage[i].median * 1e-3 : 0.0,
                device_total > 0 ? 100.0 * per_stage[i].median / device_total : 0.0);
  }
  if (shares.size() > 1) std::printf("  tiles: %s\n", cli::describe_shares(shares).c_str());
}

}  // namespace

int run_bench_scene(const SceneBenchOptions& o) {
  if (o.runs < 1) throw Error("--runs must be at least 1");
  // "demo:NAME": a demo's scene (demos/common/demo.h) as it stands at time 0.
  const Scene scene = o.scene.rfind("demo:", 0) == 0 ? demo::make_demo(o.scene.substr(5))->build().scene
                                                     : load_scene(o.scene);
  const ClContexts devices(select_devices(o.device));
  std::printf("zrak bench --scene %s on %s (%s), median of %d runs after a warm-up\n", o.scene.c_str(),
              devices.names().c_str(), devices.front().device().platform_name.c_str(), o.runs);
  for (const Config& c : kConfigs) {
    if (!c.point_lights && !has_area_light(scene)) {
      std::printf("\n(%s: the scene has no area light)\n", c.label);
      continue;
    }
    for (const int size : o.sizes) bench_config(devices, scene, c, size, o);
  }
  return 0;
}

}  // namespace zrak
