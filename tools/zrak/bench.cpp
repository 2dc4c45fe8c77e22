#include "tools/zrak/bench.h"

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "host/accel/kdtree.h"
#include "host/cl/context.h"
#include "host/core/check.h"
#include "host/accel/ray_sets.h"
#include "host/render/ray_tracer.h"
#include "host/scene/mesh.h"
#include "tools/zrak/bench_stats.h"
#ifdef ZRAK_HAVE_EMBREE
#include "host/accel/embree_reference.h"
#include "host/core/timing.h"
#include "host/core/image_size.h"
#endif

namespace zrak {
namespace {


double mrays_per_s(size_t rays, double seconds) {
  return seconds > 0.0 ? static_cast<double>(rays) / seconds * 1e-6 : 0.0;
}

// --- Agreement between two engines on the same rays ---------------------------------------

// Per ray, 1 when the engine found something: a closest hit, or an occluder.
std::vector<zk_u32> hit_flags(const std::vector<DevHit>& hits) {
  std::vector<zk_u32> flags(hits.size());
  for (size_t i = 0; i < hits.size(); ++i) flags[i] = hits[i].id != ZK_MISS ? 1u : 0u;
  return flags;
}

struct Agreement {
  size_t rays = 0, differ = 0;
};

#ifdef ZRAK_HAVE_EMBREE
Agreement compare_flags(const std::vector<zk_u32>& a, const std::vector<zk_u32>& b) {
  ZK_ASSERT(a.size() == b.size(), "engines answered different numbers of rays");
  Agreement g;
  g.rays = a.size();
  for (size_t i = 0; i < a.size(); ++i) g.differ += a[i] != b[i] ? 1 : 0;
  return g;
}
#endif

std::string format_agreement(const Agreement& g) {
  if (g.rays == 0) return "-";
  const double percent = 100.0 * static_cast<double>(g.rays - g.differ) / static_cast<double>(g.rays);
  return format("%.4f%% (%zu of %zu differ)", percent, g.differ, g.rays);
}

// --- What is measured ---------------------------------------------------------------------

struct RaySet {
  const char* label;  // first column of the table
  std::vector<DevRay> rays;
  bool occlusion;     // any-hit queries (shadow rays); closest-hit otherwise
  bool also_sorted = false;  // a second zrak row: the same rays sorted on the device first (timed)
};

// One line of the table: a figure per engine. Build rows are times (lower is better), ray
// rows are rates (higher is better).
struct Row {
  std::string label;
  bool is_time = false;
  std::optional<Summary> zrak, embree1, embree16;
};

struct RayResults {
  Row row;
  Agreement zrak_vs_embree1, embree16_vs_embree1;
  RayTracer::LaneStats lanes;  // zrak's packets on this set
  std::optional<Summary> sorted;  // zrak on the same rays sorted first (--sort)
};

// The build row as a rate, Mtris/s (higher is better): the same runs, inverted.
Row build_rate(const Row& build_ms, size_t triangles) {
  auto invert = [&](const std::optional<Summary>& ms) -> std::optional<Summary> {
    if (!ms || ms->min <= 0.0) return std::nullopt;
    const double per_ms = static_cast<double>(triangles) * 1e-3;  // Mtris/s = triangles / ms / 1000
    return Summary{per_ms / ms->median, per_ms / ms->max, per_ms / ms->min};
  };
  return {"build   Mtris/s", false, invert(build_ms.zrak), invert(build_ms.embree1), invert(build_ms.embree16)};
}

// The timed runs, then one more untimed with the packets' lane counts on. With `sorted`
// (the set's rays also traced sorted, RayTracer::Order::kSorted), each run times both orders
// back to back, so that the two rows compare the same moments of a busy machine.
Summary time_zrak(RayTracer& tracer, const RaySet& set, int runs, std::vector<zk_u32>& flags,
                  RayTracer::LaneStats& lanes, std::optional<Summary>* sorted = nullptr) {
  tracer.upload_rays(set.rays);
  auto run = [&](RayTracer::Order order) {
    return mrays_per_s(set.rays.size(), set.occlusion ? tracer.run_occluded(order) : tracer.run_closest(order));
  };
  std::vector<double> given_runs, sorted_runs;
  for (int r = 0; r <= runs; ++r) {  // run 0 warms up
    const double g = run(RayTracer::Order::kAsGiven);
    if (r > 0) given_runs.push_back(g);
    if (!sorted) continue;
    const double o = run(RayTracer::Order::kSorted);
    if (r > 0) sorted_runs.push_back(o);
  }
  if (sorted) *sorted = summarize(sorted_runs);
  tracer.set_lane_stats(true);
  run(RayTracer::Order::kAsGiven);
  lanes = tracer.lane_stats();
  tracer.set_lane_stats(false);
  flags = set.occlusion ? tracer.download_occluded() : hit_flags(tracer.download_hits());
  return summarize(given_runs);
}

#ifdef ZRAK_HAVE_EMBREE
Summary time_embree(const EmbreeScene& embree, const RaySet& set, EmbreePacket packet, int runs,
                    std::vector<zk_u32>& flags) {
  std::vector<DevHit> hits(set.rays.size());
  std::vector<zk_u32> occluded(set.rays.size());
  const Summary s = measure(runs, [&] {
    return mrays_per_s(set.rays.size(), set.occlusion ? embree.time_occluded(set.rays, occluded, packet)
                                                      : embree.time_closest(set.rays, hits, packet));
  });
  flags = set.occlusion ? std::move(occluded) : hit_flags(hits);
  return s;
}
#endif

// --- Printing -----------------------------------------------------------------------------

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) break;
    const size_t start = line.find_first_not_of(" \t", colon + 1);
    return start == std::string::npos ? "unknown CPU" : line.substr(start);
  }
  return "unknown CPU";
}

std::string file_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Continuation lines of a multi-line block start under the first line's text.
std::string indent_lines(const std::string& text, const std::string& indent) {
  std::string out;
  for (char c : text) {
    out += c;
    if (c == '\n') out += indent;
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

constexpr size_t kLabelWidth = 19;
constexpr size_t kCellWidth = 18;

// `text` padded with spaces to `width` characters; counts UTF-8 characters, not bytes
// (printf's %-18s would misalign every cell holding a "±").
std::string pad(const std::string& text, size_t width) {
  size_t chars = 0;
  for (unsigned char c : text) chars += (c & 0xC0u) != 0x80u ? 1 : 0;
  return chars >= width ? text + " " : text + std::string(width - chars, ' ');
}

std::string trim_right(std::string s) {
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// zrak's speed over Embree-1's: > 1 means zrak is faster, for times and rates alike.
std::string format_ratio(const Row& row) {
  if (!row.zrak || !row.embree1 || row.zrak->median <= 0.0 || row.embree1->median <= 0.0) return "-";
  const double ratio =
      row.is_time ? row.embree1->median / row.zrak->median : row.zrak->median / row.embree1->median;
  return format("%.2fx", ratio);
}

void print_row(const Row& row, bool with_embree) {
  std::string line = pad(row.label, kLabelWidth) + pad(format_summary(row.zrak), kCellWidth);
  if (with_embree)
    line += pad(format_summary(row.embree1), kCellWidth) + pad(format_summary(row.embree16), kCellWidth) +
            format_ratio(row);
  std::printf("%s\n", trim_right(line).c_str());
}

void check_options(const BenchOptions& o) {
  if (o.mesh.empty()) throw Error("bench: --mesh FILE is required");
  if (o.size < 1 || o.size > kMaxImageSide)
    throw Error("bench: --size must be between 1 and " + std::to_string(kMaxImageSide) + " pixels, not " +
                std::to_string(o.size));
  if (o.runs < 1) throw Error("bench: --runs must be at least 1, not " + std::to_string(o.runs));
}

}  // namespace

int run_bench(const BenchOptions& options) {
  check_options(options);
  const int runs = options.runs;

#ifdef ZRAK_HAVE_EMBREE
  const bool with_embree = options.embree;
#else
  const bool with_embree = false;
#endif

  // Mesh and device.
  const Mesh mesh = load_mesh(options.mesh);
  ClContext cl(select_device(options.device));
  std::string header = format("zrak bench: %s, %zu triangles", file_name(options.mesh).c_str(), mesh.triangle_count());
  if (mesh.degenerate_count > 0) header += format(" (%zu degenerate)", mesh.degenerate_count);
  std::printf("%s, %dx%d, device %s\n", header.c_str(), options.size, options.size, cl.device().summary().c_str());
  std::printf("cpu:       %s, %u hardware threads\n", cpu_model().c_str(), std::thread::hardware_concurrency());
  std::fflush(stdout);

  // Builds: zrak's kd-tree, then Embree's BVH. The last one built is the one traced.
  Row build{"build   ms", true, {}, {}, {}};
  KdTree tree;
  build.zrak = measure(runs, [&] {
    const Clock::time_point start = Clock::now();
    KdTree built = build_kdtree(mesh, options.kd);
    const double ms = ms_since(start);
    tree = std::move(built);
    return ms;
  });
  std::printf("kd-tree:   %s\n", indent_lines(format_stats(tree.stats), "           ").c_str());
#ifdef ZRAK_HAVE_EMBREE
  std::optional<EmbreeScene> embree;
  if (with_embree) {
    build.embree1 = measure(runs, [&] {
      embree.reset();  // the old scene goes before the new build, outside its timing
      embree.emplace(mesh);
      return embree->build_ms();
    });
    std::printf("embree:    %s, RTC_BUILD_QUALITY_MEDIUM (default), queries on %u threads\n",
                embree_version().c_str(), std::thread::hardware_concurrency());
  }
#else
  if (options.embree)
    std::printf("embree:    not available: this zrak was built without Embree 3 (install libembree-dev "
                "and reconfigure); zrak's figures only\n");
#endif

  // The ray sets, secondary rays from zrak's primary hits.
  RayTracer tracer(cl, mesh, tree);
  std::printf("zrak:      %d ray%s per work item (ZRAK_PACKET_WIDTH overrides)%s\n", tracer.packet_width(),
              tracer.packet_width() == 1 ? "" : "s",
              options.sort_secondary ? "; \"sorted\" rows: the rays sorted on the device first, the sort timed" : "");
  const Bounds3 bounds = mesh.bounds();
  std::vector<RaySet> sets;
  sets.push_back({"primary Mrays/s", primary_rays(frame_bounds(bounds, options.size, options.size)), false});
  const std::vector<DevHit> primary_hits = tracer.closest(sets[0].rays);
  sets.push_back({"shadow  Mrays/s", shadow_rays(mesh, sets[0].rays, primary_hits, bench_light_position(bounds)), true,
                  options.sort_secondary});
  sets.push_back({"incoh.  Mrays/s", incoherent_rays(mesh, sets[0].rays, primary_hits), false, options.sort_secondary});
  if (options.shuffle) {  // the same rays for every engine, in one random order (a fixed seed)
    std::mt19937 random(12345);
    for (size_t s = 1; s < sets.size(); ++s) std::shuffle(sets[s].rays.begin(), sets[s].rays.end(), random);
  }
  std::printf("rays:      primary %zu (closest hit, every pixel), shadow %zu (occlusion), incoh. %zu "
              "(closest hit)\n",
              sets[0].rays.size(), sets[1].rays.size(), sets[2].rays.size());
  std::printf("timing:    median of %d runs after 1 warm-up; ±N%%: every run within N%% of the median\n", runs);
  std::fflush(stdout);

  // Tracing: the same rays through every engine.
  std::vector<RayResults> results;
  for (const RaySet& set : sets) {
    RayResults r;
    r.row.label = set.label;
    if (!set.rays.empty()) {
      std::vector<zk_u32> zrak_flags;
      r.row.zrak = time_zrak(tracer, set, runs, zrak_flags, r.lanes, set.also_sorted ? &r.sorted : nullptr);
#ifdef ZRAK_HAVE_EMBREE
      if (with_embree) {
        std::vector<zk_u32> flags1, flags16;
        r.row.embree1 = time_embree(*embree, set, EmbreePacket::k1, runs, flags1);
        r.row.embree16 = time_embree(*embree, set, EmbreePacket::k16, runs, flags16);
        r.zrak_vs_embree1 = compare_flags(zrak_flags, flags1);
        r.embree16_vs_embree1 = compare_flags(flags16, flags1);
      }
#endif
    }
    results.push_back(std::move(r));
  }

  // The table.
  std::printf("\n");
  std::string head = pad("", kLabelWidth) + pad("zrak", kCellWidth);
  if (with_embree) head += pad("embree-1", kCellWidth) + pad("embree-16", kCellWidth) + "zrak/embree-1";
  std::printf("%s\n", trim_right(head).c_str());
  print_row(build, with_embree);
  print_row(build_rate(build, mesh.triangle_count() - mesh.degenerate_count), with_embree);
  for (const RayResults& r : results) {
    print_row(r.row, with_embree);
    if (r.sorted) {  // beside the same Embree figures
      Row sorted = r.row;
      sorted.label = r.row.label.substr(0, 7) + " sorted";
      sorted.zrak = r.sorted;
      print_row(sorted, with_embree);
    }
  }
  if (tracer.packet_width() > 1) {
    // How full the packets were: the share of lanes busy at a node visit, over all visits,
    // and of the lanes that visited a node, how many were finished one by one.
    std::printf("\npacket lanes (%d per packet): the share busy at a node visit; lanes handed on to walk a subtree "
                "alone\n",
                tracer.packet_width());
    for (const RayResults& r : results)
      if (r.lanes.visits > 0)
        std::printf("%s%5.1f%% busy over %.1f visits per packet; %llu lanes went on alone\n",
                    pad(r.row.label.substr(0, 7), kLabelWidth).c_str(), 100.0 * r.lanes.occupancy(tracer.packet_width()),
                    double(r.lanes.visits) / double(std::max<uint64_t>(1, r.lanes.packets)),
                    static_cast<unsigned long long>(r.lanes.alone));
  }
  if (with_embree) {
    std::printf("zrak/embree-1 is zrak's speed over Embree's (1-ray queries): build = embree ms / zrak ms,\n"
                "rays = zrak Mrays/s / embree Mrays/s; above 1 means zrak is faster.\n");

    // Agreement: the figures above are for the same work.
    std::printf("\nagreement on the same rays (hit/miss; occluded or not for shadow rays):\n");
    std::printf("%s%s%s\n", pad("", kLabelWidth).c_str(), pad("zrak vs embree-1", 2 * kCellWidth).c_str(),
                "embree-16 vs embree-1");
    for (const RayResults& r : results)
      std::printf("%s%s%s\n", pad(r.row.label.substr(0, 7), kLabelWidth).c_str(),
                  pad(format_agreement(r.zrak_vs_embree1), 2 * kCellWidth).c_str(),
                  format_agreement(r.embree16_vs_embree1).c_str());
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace zrak
