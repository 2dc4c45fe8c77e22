// Deforming sub-scenes (docs/architecture.md, "Deforming sub-scenes"): a sub-scene's tree
// replaced on the device (RayTracer::replace_sub_scene) gives the hand-computed hits of its
// new triangles while the sub-scenes around it keep theirs; BART's animated triangles (`tpa`)
// through the renderer cover the pixels their hand-computed corners project to at each time.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>
#include <vector>

#include "host/accel/instances.h"
#include "host/accel/triangle_wald.h"
#include "host/animated/animated_scene.h"
#include "host/render/ray_tracer.h"
#include "host/render/renderer.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/temp_dir.h"

using namespace zrak;

namespace {

// One triangle (x, y, z), (x + 0.5, y, z), (x, y + 0.5, z) per cell of an n × n grid of
// spacing `step` (step 0: every triangle at the same place).
Mesh grid(int n, float step, float z) {
  Mesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = i * step, y = j * step;
      const uint32_t v = static_cast<uint32_t>(m.positions.size());
      m.positions.push_back({x, y, z});
      m.positions.push_back({x + 0.5f, y, z});
      m.positions.push_back({x, y + 0.5f, z});
      m.triangles.push_back({v, v + 1, v + 2});
    }
  return m;
}

Mesh one_triangle(float x, float z) {
  Mesh m;
  m.positions = {{x, 0, z}, {x + 1, 0, z}, {x, 1, z}};
  m.triangles = {{0, 1, 2}};
  return m;
}

DevRay down(float x, float y) { return make_ray(Vec3(x, y, 5.0f), Vec3(0, 0, -1), 0.0f, kInfinity); }

}  // namespace

TEST_CASE("deforming: a replaced sub-scene's tree gives its new triangles' hits, its neighbours keep theirs", "[cl]") {
  const int n = 8;
  // Sub-scene 1 starts as n² triangles on one spot (a small tree) and then spreads over a grid
  // (a bigger one: it no longer fits its place and moves past sub-scene 2).
  std::vector<SubSceneAccel> subs = {build_sub_scene_accel(one_triangle(-10, 0)),
                                     build_sub_scene_accel(grid(n, 0.0f, 1.0f)),
                                     build_sub_scene_accel(one_triangle(20, 2))};
  const size_t first_nodes = subs[1].tree.nodes.size();
  RayTracer tracer(test_cl_context(), subs);
  const std::vector<InstancePlacement> placed = {{0, glm::mat4(1.0f)}, {1, glm::mat4(1.0f)}, {2, glm::mat4(1.0f)}};
  tracer.set_instances(placed);
  const uint32_t old_node_base = tracer.sub_scene(1).node_base;

  for (int round = 0; round < 2; ++round) {
    CAPTURE(round);
    // Round 0 spreads the grid (z = 1); round 1 lifts it to z = 3 (the same tree shape: in place).
    const float z = round == 0 ? 1.0f : 3.0f;
    // At packet width 1 the program's stack bounds the depth (RayTracer::replace_sub_scene).
    KdBuildOptions options;
    if (tracer.kd_stack() > 0) options.max_depth = tracer.kd_stack() - 1;
    const SubSceneAccel spread = build_sub_scene_accel(grid(n, 1.0f, z), {}, options);
    if (round == 0) REQUIRE(spread.tree.nodes.size() > first_nodes);  // it must move
    tracer.replace_sub_scene(1, spread);
    tracer.set_instances(placed);
    if (round == 0) CHECK(tracer.sub_scene(1).node_base != old_node_base);

    std::vector<DevRay> rays;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) rays.push_back(down(i + 0.1f, j + 0.2f));
    rays.push_back(down(-9.8f, 0.3f));  // sub-scene 0's triangle at z = 0
    rays.push_back(down(20.2f, 0.3f));  // sub-scene 2's at z = 2
    rays.push_back(down(0.4f, 0.4f));   // between the grid's triangles: a miss
    const std::vector<DevHit> hits = tracer.closest(rays);
    for (int i = 0; i < n * n; ++i) {
      CAPTURE(i);
      CHECK(hits[i].id == 1u + static_cast<uint32_t>(i));  // instance 1's ids follow instance 0's one
      CHECK(hits[i].t == Approx(5.0f - z));
      CHECK(hits[i].u == Approx(0.2f).margin(1e-5));        // (0.1, 0.2) in a triangle of legs 0.5
      CHECK(hits[i].v == Approx(0.4f).margin(1e-5));
    }
    CHECK(hits[n * n].id == 0u);
    CHECK(hits[n * n].t == Approx(5.0f));
    CHECK(hits[n * n + 1].id == 1u + n * n);
    CHECK(hits[n * n + 1].t == Approx(3.0f));
    CHECK(hits[n * n + 2].id == ZK_MISS);
  }
  // A tree deeper than the GPU path's stack is refused there.
  if (tracer.kd_stack() > 0) {
    KdBuildOptions deep;
    deep.max_depth = tracer.kd_stack() + 4;
    const SubSceneAccel too_deep = build_sub_scene_accel(grid(n, 1.0f, 0.0f), {}, deep);
    if (too_deep.tree.stats.depth + 1 > tracer.kd_stack())
      CHECK_THROWS_WITH(tracer.replace_sub_scene(1, too_deep), Catch::Matchers::Contains("deeper than"));
  }
  // Another primitive count is refused.
  CHECK_THROWS_WITH(tracer.replace_sub_scene(1, build_sub_scene_accel(grid(2, 1.0f, 0.0f))),
                    Catch::Matchers::Contains("keeps its primitives"));
}

TEST_CASE("deforming: BART tpa triangles render where their hand-computed corners project", "[cl]") {
  test::TempDir dir;
  // The camera at z = 5 looks at the origin (45°, 24 × 24): pixel column 4 sees x ≈ −1.29 and
  // column 19 x ≈ +1.29 on the plane z = 0, row 12 y ≈ 0. The triangle covers x = −1.29 at
  // t = 0, x = +1.29 at t = 1, and at t = 0.5 (corners (−1.75, −4), (1.75, −4), (0, 4)) only
  // |x| < 0.875 at y = 0: neither.
  const std::string path = dir.file("tpa.aff");
  std::ofstream(path) << "v from 0 0 5 at 0 0 0 up 0 1 0 angle 45 hither 1 resolution 24 24\n"
                         "a 0 1 3\n"
                         "am 0 0 0\n"
                         "l 0 0 5\n"
                         "fm 0 0 0  1 1 1  0 0 0  1 0 1\n"
                         "tpa 2\n"
                         "0  -4 -4 0 0 0 1  -0.5 -4 0 0 0 1  -0.5 4 0 0 0 1\n"
                         "1  0.5 -4 0 0 0 1  4 -4 0 0 0 1  0.5 4 0 0 0 1\n";
  AnimatedScene a = load_animated_scene(path);
  REQUIRE(a.deforming.size() == 1);
  Renderer renderer(test_cl_context(), a.scene);
  RenderSettings s = a.scene.settings;
  s.max_depth = 0;
  const auto pixel = [&](const std::vector<float>& rgb, int x, int y) {
    const size_t i = 3 * (static_cast<size_t>(y) * s.width + x);
    return rgb[i] + rgb[i + 1] + rgb[i + 2];
  };
  const struct {
    double t;
    bool left, centre, right;
  } cases[] = {{0.0, true, false, false}, {0.5, false, true, false}, {1.0, false, false, true},
               {0.0, true, false, false}};  // and back: nothing of the later frames stays
  for (const auto& c : cases) {
    CAPTURE(c.t);
    a.apply(c.t);
    const Renderer::DeformTimes times = renderer.update_sub_scenes(a.scene.sub_scenes, a.deforming);
    CHECK(times.total_ms() >= 0.0);
    renderer.set_instances(a.scene.instances);
    renderer.set_camera(a.scene.camera);
    const std::vector<float> rgb = renderer.render(s);
    CHECK((pixel(rgb, 4, 12) > 0.1f) == c.left);
    CHECK((pixel(rgb, 12, 12) > 0.1f) == c.centre);
    CHECK((pixel(rgb, 19, 12) > 0.1f) == c.right);
    CHECK(pixel(rgb, 0, 0) == 0.0f);  // (−2.0, 2.0): outside the triangle at every time
  }
}

TEST_CASE("deforming: a deformation that did not change keeps the progressive accumulation", "[cl]") {
  test::TempDir dir;
  const std::string path = dir.file("still.aff");
  std::ofstream(path) << "v from 0 0 5 at 0 0 0 up 0 1 0 angle 45 hither 1 resolution 8 8\n"
                         "a 0 1 2\nl 0 0 5\nfm 0 0 0  1 1 1  0 0 0  1 0 1\n"
                         "tpa 2\n"
                         "0  -1 -1 0 0 0 1  1 -1 0 0 0 1  0 1 0 0 0 1\n"
                         "1  -1 -1 1 0 0 1  1 -1 1 0 0 1  0 1 1 0 0 1\n";
  AnimatedScene a = load_animated_scene(path);
  Renderer renderer(test_cl_context(), a.scene);
  RenderSettings s = a.scene.settings;
  s.samples_per_pixel = 1;
  const auto frame = [&](double t) {
    a.apply(t);
    renderer.update_sub_scenes(a.scene.sub_scenes, a.deforming);
    renderer.set_instances(a.scene.instances);
    renderer.set_camera(a.scene.camera);
    renderer.accumulate(s);
    return renderer.accumulated_samples();
  };
  CHECK(frame(0.25) == 1);
  CHECK(frame(0.25) == 2);  // paused: the same vertices, the samples add up
  CHECK(frame(0.5) == 1);   // moved: it starts again
  CHECK(frame(0.5) == 2);
}
