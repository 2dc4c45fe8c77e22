// `zrak render`: a scene file through the renderer (host/render/renderer.h), or the preview
// (host/render/preview.h) with --preview; a summary of rays and per-stage times at the end.
#include <chrono>
#include <cstdio>
#include <string>

#include "host/cl/context.h"
#include "host/core/file_io.h"
#include "host/core/image_io.h"
#include "host/render/preview.h"
#include "host/render/renderer.h"
#include "host/scene/scene_file.h"
#include "tools/zrak/commands.h"
#include "tools/zrak/device_shares.h"
#include "tools/zrak/progress.h"
#include "tools/zrak/slice.h"

namespace zrak::cli {
namespace {

double ms_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

RenderSettings settings_for(const Scene& scene, const RenderOptions& o) {
  RenderSettings settings = scene.settings;
  if (o.width > 0) settings.width = o.width, settings.height = o.height;
  if (o.spp > 0) settings.samples_per_pixel = o.spp;
  if (o.area_samples > 0) settings.area_light_samples = o.area_samples;
  if (o.glossy_samples > 0) settings.glossy_samples = o.glossy_samples;
  if (o.depth >= 0) settings.max_depth = o.depth;
  if (o.tile > 0) settings.tile_size = o.tile;
  if (o.seed >= 0) settings.seed = static_cast<uint32_t>(o.seed);
  if (!o.shadows.empty()) settings.shadows = o.shadows == "opaque" ? ShadowMode::kOpaque : ShadowMode::kFiltered;
  return settings;
}

LoadOptions load_options(const RenderOptions& o) {
  LoadOptions options;
  options.strict = o.strict;
  if (o.view.size() == 2) options.view = {o.view[0], o.view[1]};
  return options;
}

int run_render(const RenderOptions& o) {
  set_read_root(o.root);
  // An AFF file is an animation even without --time: its frame at 0 s (or --time's).
  if (o.has_time || !o.frames.empty() || lower_extension(o.input) == ".aff") return run_render_animation(o);
  using Clock = std::chrono::steady_clock;
  if (!o.out.empty()) check_writable_path(o.out);
  if (!o.sums.empty()) check_writable_path(o.sums);
  if (o.preview && (!o.sums.empty() || !o.samples.empty()))
    throw Error("--preview draws no samples: not with --samples or --sums");
  const auto t0 = Clock::now();
  const Scene scene = load_scene(o.input, load_options(o));
  if (!scene.default_view.empty()) std::printf("zrak render: the model's camera, for a scene file: \"camera\": %s\n", scene.default_view.c_str());
  const auto t1 = Clock::now();
  const ClContexts devices(select_devices(o.device));
  const auto t_device = Clock::now();

  const RenderSettings full = settings_for(scene, o);
  const SampleSlice slice = parse_sample_slice(o.samples, full.samples_per_pixel);
  const RenderSettings settings = slice_settings(full, slice);  // the whole render without --samples

  if (o.preview) {
    if (devices.size() > 1) throw Error("--preview runs on one device: give --device one index or name");
    ClContext& cl = devices.front();
    const PreviewImage image = render_preview(cl, scene, settings.width, settings.height);
    write_image(o.out, image.width, image.height, image.rgb);
    std::printf("zrak render --preview: %s → %s, %dx%d, %zu of %zu rays hit, trace %.2f ms\n", o.input.c_str(),
                o.out.c_str(), image.width, image.height, image.hits, image.rgb.size() / 3, image.trace_seconds * 1e3);
    return 0;
  }

  for (ClContext* cl : devices.get()) cl->program();  // the kernels, from the cache when they were built before
  const auto t_kernels = Clock::now();
  Renderer renderer(devices.get(), scene);
  const auto t2 = Clock::now();
  RenderStats stats;
  const std::vector<float> rgb = renderer.render(settings, &stats, [](double done) { show_progress(done); });
  if (!o.out.empty()) write_image(o.out, settings.width, settings.height, rgb);
  if (!o.sums.empty()) write_slice_sums(o.sums, scene, full, slice, renderer, devices.names());

  const double device_ms = [&] {
    double sum = 0;
    for (double ms : stats.stage_ms) sum += ms;
    return sum;
  }();
  const size_t rays = stats.camera_rays + stats.secondary_rays + stats.shadow_rays;
  const std::string outputs = o.out.empty() ? o.sums : o.sums.empty() ? o.out : o.out + " and " + o.sums;
  std::printf("zrak render: %s → %s, %dx%d, %d spp, on %s\n", o.input.c_str(), outputs.c_str(), settings.width,
              settings.height, settings.samples_per_pixel, devices.names().c_str());
  if (!o.samples.empty())
    std::printf("  samples %u:%u of %u\n", slice.first, slice.end, slice.total);
  const Renderer::SetupTimes& setup = renderer.setup_times();
  std::printf("  load %.1f ms, device %.1f ms, kernels %.1f ms, setup %.1f ms (bake %.1f, kd-trees %.1f, upload %.1f), "
              "frame %.1f ms in %d batch%s, %d shading chunk%s\n",
              ms_between(t0, t1), ms_between(t1, t_device), ms_between(t_device, t_kernels), ms_between(t_kernels, t2),
              setup.bake_ms, setup.trees_ms, setup.upload_ms,
              stats.total_ms, stats.batches, stats.batches == 1 ? "" : "es",
              stats.shade_chunks, stats.shade_chunks == 1 ? "" : "s");
  if (stats.devices.size() > 1) std::printf("  tiles: %s\n", describe_shares(stats.devices).c_str());
  {
    size_t prims = 0, refs = 0, nodes = 0;
    double build_ms = 0;
    for (const KdBuildStats& t : renderer.tree_stats()) {
      prims += t.primitives;
      refs += t.references;
      nodes += t.nodes;
      build_ms += t.build_ms;
    }
    std::printf("  kd-trees: %zu (%zu primitives, %zu nodes, %.2f references per primitive, %.1f ms of builds)\n",
                renderer.tree_stats().size(), prims, nodes, prims > 0 ? double(refs) / double(prims) : 0.0, build_ms);
  }
  std::printf("  rays: %zu camera, %zu reflected/refracted (to depth %d), %zu shadow; %.2f Mrays/s over the frame's "
              "device time (%.1f ms)\n",
              stats.camera_rays, stats.secondary_rays, stats.max_depth_reached, stats.shadow_rays,
              device_ms > 0 ? rays / device_ms * 1e-3 : 0.0, device_ms);
  for (int s = 0; s < kStageCount; ++s)
    std::printf("    %-22s %9.2f ms\n", stage_name(static_cast<Stage>(s)), stats.stage_ms[s]);
  return 0;
}

}  // namespace zrak::cli
