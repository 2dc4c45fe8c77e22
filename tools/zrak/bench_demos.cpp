// `zrak bench --demos`: the 2010 thesis's measurements (its §8.4) on zrak's three demo
// scenes: frames per second at 128², 256², 512², 1024² for tile sizes 8 … 1024 with one
// point light, and at 512² with an area light and with anti-aliasing. A frame is what the
// interactive demo does each frame: the demo's update, the top level rebuilt and uploaded,
// the frame rendered. Printed, written as CSV and drawn as a PNG chart beside the thesis's
// own figures (tools/zrak/thesis-fps.csv, embedded), with the ratio zrak/thesis. On several
// devices (--device all|0,1) each case also says how the camera rays (the tiles) were shared.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>


#include "demos/common/demo.h"
#include "host/cl/context.h"
#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/image_io.h"
#include "host/render/renderer.h"
#include "tools/zrak/bench.h"
#include "tools/zrak/bench_stats.h"
#include "tools/zrak/device_shares.h"
#include "tools/zrak/progress.h"
#include "tools/zrak/thesis_fps.h"

namespace zrak {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::array<int, 4> kSizes = {128, 256, 512, 1024};
constexpr std::array<int, 8> kTiles = {8, 16, 32, 64, 128, 256, 512, 1024};

enum class Mode { kPoint, kArea, kAntiAliased };
const char* mode_label(Mode m) {
  switch (m) {
    case Mode::kPoint: return "point light";
    case Mode::kArea: return "area light";
    case Mode::kAntiAliased: return "point light + 4x AA";
  }
  return "";
}

// The thesis's name for the mode (its table's column), as tools/zrak/thesis-fps.csv spells it.
const char* thesis_mode(Mode m) {
  switch (m) {
    case Mode::kPoint: return "point light";
    case Mode::kArea: return "area light";
    case Mode::kAntiAliased: return "anti-aliasing";
  }
  return "";
}

struct Measurement {
  std::string demo;
  Mode mode = Mode::kPoint;
  int size = 0, tile = 0;
  Summary fps;
  std::optional<double> thesis;  // the thesis's FPS for this cell; none where it left it blank
  std::vector<DeviceShare> shares;  // each device's part of the frames' camera rays
};

// "2.14": about three significant digits, as format_summary() gives zrak's figures.
std::string format_ratio(double r) {
  return r >= 100.0 ? format("%.0f", r) : r >= 10.0 ? format("%.1f", r) : format("%.2f", r);
}

// The scene's lights as point lights, or as area lights (a point light becomes a rectangle
// light at its place, with its own edges and samples when it has them, else 1/20 of the
// scene's size and 16 samples).
std::vector<Light> lights_for(const std::vector<Light>& lights, Mode mode, float scene_size) {
  std::vector<Light> out = lights;
  for (Light& l : out) {
    if (mode != Mode::kArea) {
      l.type = LightType::kPoint;
      l.samples = 1;
      continue;
    }
    if (l.type != LightType::kPoint) continue;
    l.type = LightType::kRectangle;
    if (glm::length(glm::cross(l.edge_u, l.edge_v)) == 0.0f) {
      l.edge_u = {scene_size / 20.0f, 0.0f, 0.0f};
      l.edge_v = {0.0f, 0.0f, -scene_size / 20.0f};  // edge_u × edge_v = -y: lights downwards
    }
    if (l.samples <= 1) l.samples = 16;
  }
  return out;
}

// Frames per second over `frames` frames after one warm-up frame, `runs` times; each
// device's part of the camera rays added to *shares.
Summary measure_fps(demo::Demo& d, AnimatedScene& a, Renderer& renderer, const RenderSettings& s,
                    const std::vector<Light>& lights, int frames, int runs, double* t,
                    std::vector<DeviceShare>* shares) {
  renderer.set_lights(lights);
  auto frame = [&] {
    *t += 1.0 / 30.0;
    demo::DemoInput input;
    input.dt = 1.0 / 30.0;
    d.update(*t, input, a);
    renderer.update_sub_scenes(a.scene.sub_scenes, a.deforming);
    renderer.set_instances(a.scene.instances);
    renderer.set_camera(a.scene.camera);
    RenderStats stats;
    renderer.render(s, &stats);
    cli::add_shares(*shares, stats.devices);
  };
  return measure(runs, [&] {
    const auto t0 = Clock::now();
    for (int f = 0; f < frames; ++f) frame();
    return frames / std::chrono::duration<double>(Clock::now() - t0).count();
  });
}

void bench_demo(const ClContexts& devices, const std::string& name, const DemoBenchOptions& o,
                std::vector<Measurement>* out) {
  std::unique_ptr<demo::Demo> d = demo::make_demo(name);
  AnimatedScene a = d->build();
  Renderer renderer(devices.get(), a.scene);
  size_t primitives = 0;
  for (const KdBuildStats& st : renderer.tree_stats()) primitives += st.primitives;
  std::printf("\n%s: %s — %zu primitives in %zu sub-scenes, %zu instances, depth %d\n", name.c_str(),
              d->description().c_str(), primitives, a.scene.sub_scenes.size() + 1, a.scene.instances.size(),
              a.scene.settings.max_depth);
  Bounds3 bounds;
  for (const MeshObject& m : a.scene.meshes) bounds.extend(m.mesh.bounds());
  const float scene_size = bounds.empty() ? 10.0f : glm::length(bounds.extent());
  const std::vector<Light> base_lights = a.scene.lights;
  double t = 0.0;
  struct Case {
    Mode mode;
    int size;
  };
  std::vector<Case> cases;
  for (const int size : o.sizes) cases.push_back({Mode::kPoint, size});
  cases.push_back({Mode::kArea, 512});
  cases.push_back({Mode::kAntiAliased, 512});
  size_t done = 0;
  const size_t total = cases.size() * kTiles.size();
  for (const Case& c : cases) {
    RenderSettings s = a.scene.settings;
    s.width = s.height = c.size;
    s.samples_per_pixel = c.mode == Mode::kAntiAliased ? 4 : 1;
    const std::vector<Light> lights = lights_for(base_lights, c.mode, scene_size);
    for (const int tile : kTiles) {
      cli::show_progress(static_cast<double>(++done) / total, name);
      if (tile > c.size) continue;  // one tile covers the image already
      s.tile_size = tile;
      std::vector<DeviceShare> shares;
      const Summary fps = measure_fps(*d, a, renderer, s, lights, o.frames, o.runs, &t, &shares);
      out->push_back({name, c.mode, c.size, tile, fps, thesis_fps_table().find(name, thesis_mode(c.mode), c.size, tile),
                      shares});
    }
  }
}

// One row per measured case, in the CSV's order, zrak's figure beside the thesis's. (The
// thesis's tables have a row per tile size and a column per case; three figures a case would
// not fit a terminal.) On several devices a last column: each one's percentage of the camera
// rays, in --device order.
void print_tables(const std::vector<Measurement>& m, const std::vector<std::string>& demos, const DemoBenchOptions& o,
                  size_t device_count) {
  for (const std::string& demo : demos) {
    std::printf("\n%s — FPS (zrak: median of %d runs of %d frames; ±: every run within that of the median)\n",
                demo.c_str(), o.runs, o.frames);
    // One width less for "zrak FPS": its cells' '±' is two bytes that printf counts as two.
    std::printf("  %-19s %5s %5s %11s %11s %12s%s\n", "mode", "size", "tile", "zrak FPS", "thesis FPS", "zrak/thesis",
                device_count > 1 ? "  tiles per device %" : "");
    for (const Measurement& x : m) {
      if (x.demo != demo) continue;
      std::printf("  %-19s %5d %5d %12s %11s %12s%s\n", mode_label(x.mode), x.size, x.tile,
                  format_summary(x.fps).c_str(), x.thesis ? format("%g", *x.thesis).c_str() : "-",
                  x.thesis ? format_ratio(x.fps.median / *x.thesis).c_str() : "-",
                  device_count > 1 ? ("  " + cli::share_percentages(x.shares)).c_str() : "");
    }
  }
}

void write_csv(const std::string& path, const std::vector<Measurement>& m) {
  // thesis_fps and ratio (zrak's median / the thesis's figure) are empty where the thesis has no
  // figure; device_shares: each device's percentage of the camera rays, '/' between them
  // ("100.0" on one device).
  std::string text = "demo,mode,size,tile,fps_median,fps_min,fps_max,thesis_fps,ratio,device_shares\n";
  for (const Measurement& x : m)
    text += format("%s,%s,%d,%d,%.3f,%.3f,%.3f,%s,%s,%s\n", x.demo.c_str(), mode_label(x.mode), x.size, x.tile,
                   x.fps.median, x.fps.min, x.fps.max, x.thesis ? format("%g", *x.thesis).c_str() : "",
                   x.thesis ? format("%.3f", x.fps.median / *x.thesis).c_str() : "",
                   cli::share_percentages(x.shares).c_str());
  write_file_atomic(path, text.data(), text.size());
}

// FPS against tile size (log₂ axis), one line per resolution (point light), one chart per
// demo side by side; the thesis's figures for the same sizes in the same colours, dashed
// with hollow squares. Labels need a font (fonts-dejavu-core) and OpenImageIO; without either
// the chart has none.
void write_chart(const std::string& path, const std::vector<Measurement>& m, const std::vector<std::string>& demos,
                 const DemoBenchOptions& o) {
  const int panel_w = 420, panel_h = 320, margin = 50;
  const int width = panel_w * static_cast<int>(demos.size()), height = panel_h;
  std::vector<float> rgb(static_cast<size_t>(width) * height * 3, 1.0f);
  auto plot = [&](int x, int y, const Vec3& c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    float* p = &rgb[3 * (static_cast<size_t>(y) * width + x)];
    p[0] = c.x, p[1] = c.y, p[2] = c.z;
  };
  auto line = [&](float x0, float y0, float x1, float y1, const Vec3& c, int thick) {
    const int n = static_cast<int>(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0))) + 1;
    for (int i = 0; i <= n; ++i) {
      const float f = static_cast<float>(i) / n;
      for (int dx = -thick / 2; dx <= thick / 2; ++dx)
        for (int dy = -thick / 2; dy <= thick / 2; ++dy)
          plot(static_cast<int>(x0 + f * (x1 - x0)) + dx, static_cast<int>(y0 + f * (y1 - y0)) + dy, c);
    }
  };
  // 4 pixels on, 4 off: the thesis's lines, told apart from zrak's in black and white too.
  auto dashed = [&](float x0, float y0, float x1, float y1, const Vec3& c) {
    const int n = static_cast<int>(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0))) + 1;
    for (int i = 0; i <= n; ++i) {
      const float f = static_cast<float>(i) / n;
      if (i / 4 % 2 == 0) plot(static_cast<int>(x0 + f * (x1 - x0)), static_cast<int>(y0 + f * (y1 - y0)), c);
    }
  };
  auto hollow_square = [&](float x, float y, const Vec3& c) {
    line(x - 3, y - 3, x + 3, y - 3, c, 1);
    line(x - 3, y + 3, x + 3, y + 3, c, 1);
    line(x - 3, y - 3, x - 3, y + 3, c, 1);
    line(x + 3, y - 3, x + 3, y + 3, c, 1);
  };
  const Vec3 colours[4] = {{0.85f, 0.2f, 0.2f}, {0.2f, 0.6f, 0.2f}, {0.2f, 0.3f, 0.85f}, {0.6f, 0.3f, 0.7f}};
  struct Label {
    int x, y;
    std::string text;
    Vec3 colour;
  };
  std::vector<Label> labels;
  for (size_t di = 0; di < demos.size(); ++di) {
    const int ox = static_cast<int>(di) * panel_w;
    // The thesis's points drawn: its figures at the sizes zrak measured, every tile it has.
    struct ThesisPoint {
      int size, tile;
      double fps;
    };
    std::vector<ThesisPoint> thesis;
    for (const int size : o.sizes)
      for (const int tile : kTiles)
        if (const auto fps = thesis_fps_table().find(demos[di], thesis_mode(Mode::kPoint), size, tile))
          thesis.push_back({size, tile, *fps});
    double top = 1.0;
    for (const Measurement& x : m)
      if (x.demo == demos[di] && x.mode == Mode::kPoint) top = std::max(top, x.fps.median);
    for (const ThesisPoint& p : thesis) top = std::max(top, p.fps);
    top = std::pow(2.0, std::ceil(std::log2(top)));
    const float x_left = ox + margin, x_right = ox + panel_w - 20, y_bottom = panel_h - 40, y_top = 30;
    auto px = [&](int tile) { return x_left + (x_right - x_left) * static_cast<float>(std::log2(tile / 8.0) / 7.0); };
    auto py = [&](double fps) { return y_bottom - (y_bottom - y_top) * static_cast<float>(fps / top); };
    const Vec3 axis(0.3f);
    line(x_left, y_bottom, x_right, y_bottom, axis, 1);
    line(x_left, y_bottom, x_left, y_top, axis, 1);
    for (const int tile : kTiles) {
      line(px(tile), y_bottom, px(tile), y_bottom + 4, axis, 1);
      labels.push_back({static_cast<int>(px(tile)) - 8, static_cast<int>(y_bottom) + 16, std::to_string(tile), axis});
    }
    for (int k = 0; k <= 4; ++k) {
      const double fps = top * k / 4.0;
      line(x_left - 4, py(fps), x_left, py(fps), axis, 1);
      labels.push_back({ox + 8, static_cast<int>(py(fps)) + 4, format("%.3g", fps), axis});
    }
    labels.push_back({ox + margin, 18, demos[di] + ": FPS vs tile size (point light)", axis});
    labels.push_back({static_cast<int>(x_right) - 40, panel_h - 6, "tile", axis});
    for (size_t si = 0; si < o.sizes.size(); ++si) {
      const Vec3& c = colours[si % 4];
      float last_x = -1, last_y = -1;
      for (const int tile : kTiles)
        for (const Measurement& x : m)
          if (x.demo == demos[di] && x.mode == Mode::kPoint && x.size == o.sizes[si] && x.tile == tile) {
            const float X = px(tile), Y = py(x.fps.median);
            if (last_x >= 0) line(last_x, last_y, X, Y, c, 2);
            line(X - 2, Y, X + 2, Y, c, 4);
            last_x = X, last_y = Y;
          }
      last_x = -1;
      for (const ThesisPoint& p : thesis) {
        if (p.size != o.sizes[si]) continue;
        const float X = px(p.tile), Y = py(p.fps);
        if (last_x >= 0) dashed(last_x, last_y, X, Y, c);
        hollow_square(X, Y, c);
        last_x = X, last_y = Y;
      }
      labels.push_back({static_cast<int>(x_right) - 70, 40 + 16 * static_cast<int>(si),
                        std::to_string(o.sizes[si]) + " px", c});
    }
    // The legend for the two styles, below the sizes' colours (20 pixels further left: the
    // thesis's label is the longest and would run off the panel).
    const int legend_y = 40 + 16 * static_cast<int>(o.sizes.size()) + 4;
    const float sample_x0 = x_right - 120, sample_x1 = x_right - 96;
    line(sample_x0, legend_y - 4, sample_x1, legend_y - 4, axis, 2);
    line((sample_x0 + sample_x1) / 2 - 2, legend_y - 4, (sample_x0 + sample_x1) / 2 + 2, legend_y - 4, axis, 4);
    labels.push_back({static_cast<int>(x_right) - 90, legend_y, "zrak", axis});
    if (!thesis.empty()) {
      dashed(sample_x0, legend_y + 12, sample_x1, legend_y + 12, axis);
      hollow_square((sample_x0 + sample_x1) / 2, legend_y + 12, axis);
      labels.push_back({static_cast<int>(x_right) - 90, legend_y + 16, "thesis, i7-920", axis});
    }
  }
  std::vector<TextLabel> texts;
  for (const Label& l : labels) {
    TextLabel t;
    t.x = l.x, t.y = l.y, t.size = 13, t.text = l.text;
    t.colour[0] = l.colour.x, t.colour[1] = l.colour.y, t.colour[2] = l.colour.z;
    texts.push_back(t);
  }
  std::vector<float> pixels = rgb;
  try {
    if (!render_text(pixels, width, height, texts, "DejaVuSans"))
      std::fprintf(stderr, "zrak bench: no font for the chart's labels (install fonts-dejavu-core)\n");
  } catch (const Error& e) {
    // OpenImageIO draws the text, loaded only now: where its module is missing (the GPU
    // check's bundle leaves its 260 libraries out, tools/gpu-check.sh) the chart is drawn
    // without labels rather than lost after minutes of measuring.
    std::fprintf(stderr, "zrak bench: the chart has no labels: %s\n", e.what());
  }
  // Written as colours, not radiance: write_image encodes linear values to sRGB, so decode.
  for (float& v : pixels) v = v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
  write_image(path, width, height, pixels);
}

}  // namespace

int run_bench_demos(const DemoBenchOptions& o) {
  if (o.runs < 1 || o.frames < 1) throw Error("--runs and --frames must be at least 1");
  const std::vector<std::string> demos = o.demos.empty() ? demo::demo_names() : o.demos;
  const std::string csv = (std::filesystem::path(o.out_dir) / "demos_fps.csv").string();
  const std::string png = (std::filesystem::path(o.out_dir) / "demos_fps.png").string();
  std::filesystem::create_directories(o.out_dir);
  check_writable_path(csv);
  check_writable_path(png);
  thesis_fps_table();  // a malformed embedded table fails now, not after minutes of measuring
  const ClContexts devices(select_devices(o.device));
  unsigned compute_units = 0;
  for (const ClContext* cl : devices.get()) compute_units += cl->device().compute_units;
  std::printf("zrak bench --demos on %s (%s, %u compute units)\n", devices.names().c_str(),
              devices.front().device().platform_name.c_str(), compute_units);
  std::vector<Measurement> m;
  for (const std::string& name : demos) bench_demo(devices, name, o, &m);
  // Said once: the two columns come from different machines and different programs.
  std::printf("\nthesis FPS: the 2010 thesis's tables (its section 8.4.1), its CPU ray tracer on an %s;\n"
              "zrak FPS: zrak on %s. zrak/thesis above 1: zrak is faster; '-': the thesis has no figure there.\n"
              "The thesis gives neither its area-light nor its anti-aliasing sample count; zrak takes a light's own\n"
              "(else 16) and 4 samples per pixel.\n",
              kThesisMachine, devices.names().c_str());
  print_tables(m, demos, o, devices.size());
  write_csv(csv, m);
  write_chart(png, m, demos, o);
  std::printf("\nwritten: %s, %s\n", csv.c_str(), png.c_str());
  return 0;
}

}  // namespace zrak
