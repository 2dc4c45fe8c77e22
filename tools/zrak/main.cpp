// zrak — command-line entry: devices, render, merge, frames, bart, trace, compare, bench.
#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <string_view>
#include <exception>
#include <iostream>

#include "host/cl/context.h"
#include "host/core/check.h"
#include "host/core/image_size.h"
#include "tools/zrak/bench.h"
#include "tools/zrak/commands.h"

namespace {
// A number that is finite: CLI11 reads "nan" and "inf" as numbers, which no option wants.
const CLI::Validator kFinite(
    [](std::string& s) -> std::string {
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) return "must be a finite number, not '" + s + "'";
      return {};
    },
    "FINITE");
}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // tables appear line by line, also through a pipe
  CLI::App app{"zrak — an interactive ray tracer on OpenCL"};
  app.require_subcommand(1);

  app.add_subcommand("devices", "List every OpenCL platform and device");

  zrak::cli::RenderOptions render;
  std::string render_size;
  CLI::App* render_cmd = app.add_subcommand("render", "Render a scene (Whitted: Phong, hard and soft shadows, reflection, refraction) into an image");
  render_cmd->add_option("input", render.input, "Scene (.json, an OBJ in the thesis's convention) or any model file")->required();
  render_cmd->add_option("-o,--out", render.out, "Output image (.png, .exr, …); optional with --sums");
  render_cmd->add_option("--size", render_size, "Image size WxH (or N for NxN); default: the scene's settings");
  render_cmd->add_option("--spp", render.spp, "Samples per pixel (anti-aliasing)")->check(CLI::Range(1, zrak::limits::kMaxSpp));
  render_cmd->add_option("--area-samples", render.area_samples, "Shadow rays per area light (lights without their own count)")
      ->check(CLI::Range(1, zrak::limits::kMaxAreaSamples));
  render_cmd->add_option("--depth", render.depth, "Maximum reflection/refraction depth (0: direct light only)")
      ->check(CLI::Range(0, zrak::limits::kMaxDepth));
  render_cmd->add_option("--glossy-samples", render.glossy_samples, "Rays in a glossy material's cone")
      ->check(CLI::Range(1, zrak::limits::kMaxGlossySamples));
  render_cmd->add_option("--tile", render.tile, "Tile size in pixels")
      ->check(CLI::Range(zrak::limits::kMinTile, zrak::limits::kMaxTile));
  render_cmd->add_option("--seed", render.seed, "Random seed")->check(CLI::Range(0LL, 4294967295LL));
  render_cmd->add_option("--shadows", render.shadows,
                         "Shadow rays through transmitting surfaces (kt > 0): filtered by kt and absorption, or "
                         "blocked as by opaque ones (default: the scene's settings, else filtered)")
      ->check(CLI::IsMember({"filtered", "opaque"}));
  render_cmd->add_flag("--preview", render.preview, "Material colour × |N·V| only, no lights");
  render_cmd->add_flag("--strict", render.strict,
                       "A texture a model names that is missing or unreadable is an error (default: a warning, and "
                       "the material's constant value)");
  render_cmd->add_option("--view", render.view,
                         "A bare model: where the camera stands, AZIMUTH,ELEVATION in degrees from the model's front "
                         "(default 30,20)")
      ->delimiter(',')
      ->expected(2)
      ->check(kFinite);
  CLI::Option* time_opt = render_cmd->add_option("--time", render.time,
      "Animated scenes (AFF, characters): render the frame at T seconds")->check(kFinite);
  CLI::Option* frames_opt = render_cmd->add_option("--frames", render.frames,
      "Animated scenes: render frames A:B (or all) to -o DIR/frame_%04d.png");
  time_opt->excludes(frames_opt);
  render_cmd->add_option("--skinning", render.skinning,
                         "Characters (--time/--frames): smooth (linear blend skinning, the skin's kd-tree rebuilt "
                         "every frame; the default) or rigid (each triangle carried by its heaviest bone)")
      ->check(CLI::IsMember({"rigid", "smooth"}));
  render_cmd->add_option("--device", render.device,
                         "Device index or name substring, or several that share the frame: all, or a list such as 0,1 "
                         "(default: ZRAK_DEVICE, then the first GPU; --preview takes one)");
  render_cmd->add_option("--root", render.root,
                         "Read only files inside DIR: includes, models, textures elsewhere are refused (for scenes "
                         "from strangers)");
  render_cmd->add_option("--samples", render.samples,
                         "Render only samples A:B (B excluded) of the --spp, numbered as the whole render numbers them");
  render_cmd->add_option("--sums", render.sums,
                         "Write the pixel sums as a .zsum slice for `zrak merge` (docs/zsum-format.md)");

  zrak::cli::FramesOptions frames_info;
  CLI::App* frames_cmd = app.add_subcommand("frames", "Print how many frames an animated scene has (for tools/zrak_farm.py)");
  frames_cmd->add_option("input", frames_info.input, "An AFF scene or a character")->required();
  frames_cmd->add_option("--root", frames_info.root, "Read only files inside DIR");

  zrak::cli::MergeOptions merge;
  CLI::App* merge_cmd = app.add_subcommand(
      "merge", "Add .zsum slices of one render's samples (render --samples A:B --sums) into its image");
  merge_cmd->add_option("slices", merge.inputs, "The slices (.zsum), together every sample once")->required();
  merge_cmd->add_option("-o,--out", merge.out, "Output image (.png, .exr, .pfm, …)")->required();

  zrak::cli::BartOptions bart;
  std::string bart_size;
  CLI::App* bart_cmd = app.add_subcommand("bart", "Render a BART animated scene's frames in order, timing update and render");
  bart_cmd->add_option("input", bart.input, "The scene's root AFF file")->required();
  bart_cmd->add_option("--size", bart_size, "Image size WxH (default: the scene's)");
  bart_cmd->add_option("--frames", bart.frames, "Frames to render: all, A:B or N (default all)");
  bart_cmd->add_option("--out", bart.out_dir, "Write every frame as DIR/frame_NNNN.png");
  bart_cmd->add_option("--csv", bart.csv, "Write per-frame times to this CSV file");
  bart_cmd->add_flag("--rebuild", bart.rebuild, "Also time one flat kd-tree rebuilt per frame (for comparison)");
  bart_cmd->add_option("--device", bart.device,
                       "Device index or name substring, or several that share each frame: all, 0,1");
  bart_cmd->add_option("--root", bart.root, "Read only files inside DIR (includes and textures elsewhere are refused)");

  zrak::cli::TraceOptions trace;
  CLI::App* trace_cmd = app.add_subcommand("trace", "Trace rays from a file against a mesh (the ray-query interface)");
  trace_cmd->add_option("--mesh", trace.mesh, "Mesh file")->required();
  trace_cmd->add_option("--rays", trace.rays, "RAYS.bin: 8 float32 per ray: ox oy oz tmin dx dy dz tmax")->required();
  trace_cmd->add_option("--out", trace.out, "HITS.bin: t, id, u, v per ray (or uint32 0/1 with --any)")->required();
  trace_cmd->add_flag("--any", trace.any, "Occlusion only: one uint32 per ray, 1 = hit in [tmin, tmax]");
  trace_cmd->add_option("--device", trace.device, "Device index or name substring (one device: a list is an error)");

  zrak::cli::CompareOptions compare;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare", "How far two images of the same size are apart: largest and mean difference, pixels differing");
  compare_cmd->add_option("a", compare.a, "An image (.pfm and .exr compare exactly; .png as its 8-bit values)")->required();
  compare_cmd->add_option("b", compare.b, "The image to compare it with")->required();

  zrak::BenchOptions bench;
  CLI::App* bench_cmd = app.add_subcommand("bench", "Build time and Mrays/s, beside Embree");
  zrak::SceneBenchOptions scene_bench;
  CLI::Option* bench_mesh = bench_cmd->add_option("--mesh", bench.mesh, "Mesh file: traversal rates beside Embree");
  CLI::Option* bench_scene = bench_cmd->add_option("--scene", scene_bench.scene,
      "Scene file (or demo:terrain|driving|robot): the renderer's stages (point light, area light ×16, 4× AA)");
  bench_mesh->excludes(bench_scene);
  zrak::DemoBenchOptions demo_bench;
  bool bench_demos = false;
  CLI::Option* demos_flag = bench_cmd->add_flag("--demos", bench_demos,
      "The thesis's FPS tables on the demo scenes: sizes × tile sizes, point light; 512² area light and 4× AA");
  demos_flag->excludes(bench_mesh)->excludes(bench_scene);
  bench_cmd->add_option("--demo", demo_bench.demos, "With --demos: only these demos (terrain, driving, robot)");
  bench_cmd->add_option("--frames", demo_bench.frames, "With --demos: frames per timed run")->check(CLI::Range(1, 1000));
  bench_cmd->add_option("--out", demo_bench.out_dir, "With --demos: where demos_fps.csv and demos_fps.png go");
  bench_cmd->add_option("--sizes", scene_bench.sizes, "With --scene: image sides to measure")->delimiter(',');
  bench_cmd->add_option("--depth", scene_bench.depth, "With --scene: maximum depth")->check(CLI::Range(0, zrak::limits::kMaxDepth));
  bench_cmd->add_option("--shadows", scene_bench.shadows, "With --scene: filtered or opaque shadows (as render's)")
      ->check(CLI::IsMember({"filtered", "opaque"}));
  bench_cmd->add_option("--size", bench.size, "Image side in pixels (primary rays = size²)");
  bench_cmd->add_flag("--embree", bench.embree, "Also measure Embree 3 on the same rays");
  bench_cmd->add_option("--runs", bench.runs, "Timed runs per figure (median reported)");
  bench_cmd->add_option("--device", bench.device,
                        "Device index or name substring; with --scene or --demos also several that share each frame "
                        "(all, 0,1), with --mesh one");
  bench_cmd->add_option("--kd-intersect-cost", bench.kd.intersect_cost,
                        "With --mesh: the SAH's cost of a primitive test (a node step costs 1)")
      ->check(kFinite & CLI::PositiveNumber);
  bench_cmd->add_option("--kd-empty-bonus", bench.kd.empty_bonus,
                        "With --mesh: the SAH's discount for cutting off empty space")
      ->check(CLI::Range(0.0f, 0.99f));
  bench_cmd->add_flag("--sort", bench.sort_secondary,
                      "With --mesh: zrak sorts the shadow and incoherent rays on the device first (timed); with --scene: the "
                      "reflected/refracted and shadow queues");
  bench_cmd->add_flag("--shuffle", bench.shuffle,
                      "With --mesh: shadow and incoherent rays in a random order (as a ray-query user may send them)");
  bench_cmd->add_option("--kd-max-depth", bench.kd.max_depth,
                        "With --mesh: the tree's depth limit (0: 8 + 1.3 log2 N)")
      ->check(CLI::Range(0, ZK_KD_MAX_DEPTH));

  CLI11_PARSE(app, argc, argv);

  try {
    if (app.got_subcommand("devices")) return zrak::cli::run_devices();
    if (render_cmd->parsed()) {
      if (!render_size.empty() && !zrak::parse_image_size(render_size, render.width, render.height)) {
        std::cerr << "zrak render: --size '" << render_size << "' is not WxH with sides 1.." << zrak::kMaxImageSide
                  << " (e.g. 1024x768)\n";
        return 2;
      }
      if (render.out.empty() && render.sums.empty()) {
        std::cerr << "zrak render: give -o OUT (an image), --sums FILE (a .zsum slice) or both\n";
        return 2;
      }
      render.has_time = time_opt->count() > 0;
      return zrak::cli::run_render(render);
    }
    if (bart_cmd->parsed()) {
      if (!bart_size.empty() && !zrak::parse_image_size(bart_size, bart.width, bart.height)) {
        std::cerr << "zrak bart: --size '" << bart_size << "' is not WxH with sides 1.." << zrak::kMaxImageSide << "\n";
        return 2;
      }
      return zrak::cli::run_bart(bart);
    }
    if (trace_cmd->parsed()) return zrak::cli::run_trace(trace);
    if (merge_cmd->parsed()) return zrak::cli::run_merge(merge);
    if (frames_cmd->parsed()) return zrak::cli::run_frames(frames_info);
    if (compare_cmd->parsed()) return zrak::cli::run_compare(compare);
    if (bench_cmd->parsed()) {
      if (bench_demos) {
        if (bench_cmd->count("--runs") > 0) demo_bench.runs = bench.runs;
        demo_bench.device = bench.device;
        if (bench_cmd->count("--sizes") > 0) demo_bench.sizes = scene_bench.sizes;
        return zrak::run_bench_demos(demo_bench);
      }
      if (!scene_bench.scene.empty()) {
        scene_bench.runs = bench.runs;
        scene_bench.sort = bench.sort_secondary;
        scene_bench.device = bench.device;
        return zrak::run_bench_scene(scene_bench);
      }
      if (bench.mesh.empty()) {
        std::cerr << "zrak bench: give --mesh FILE or --scene FILE\n";
        return 2;
      }
      return zrak::run_bench(bench);
    }
  } catch (const std::exception& e) {
    std::cerr << "zrak: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
