// `zrak render`: for now the preview render (host/render/preview.h: colour × |N·V|); the
// Whitted renderer of issue #3 replaces the shading, the rest stays.
#include <chrono>
#include <cstdio>

#include "host/cl/context.h"
#include "host/core/file_io.h"
#include "host/core/image_io.h"
#include "host/render/preview.h"
#include "host/scene/scene_file.h"
#include "tools/zrak/commands.h"

namespace zrak::cli {

int run_render(const RenderOptions& o) {
  using Clock = std::chrono::steady_clock;
  check_writable_path(o.out);
  const auto t0 = Clock::now();
  const Scene scene = load_scene(o.input);
  const auto t1 = Clock::now();
  ClContext cl(select_device(o.device));
  const PreviewImage image = render_preview(cl, scene, o.width, o.height);
  const auto t2 = Clock::now();
  write_image(o.out, image.width, image.height, image.rgb);

  const double load_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  const double render_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  const size_t rays = static_cast<size_t>(image.width) * image.height;
  std::printf("zrak render: %s, %zu triangles, %zu spheres, %dx%d → %s\n", o.input.c_str(), image.triangles,
              image.spheres, image.width, image.height, o.out.c_str());
  std::printf("  load %.1f ms, render %.1f ms (kd-tree %.1f ms, trace %.2f ms: %.2f Mrays/s, %zu of %zu rays hit) on %s\n",
              load_ms, render_ms, image.tree.build_ms, image.trace_seconds * 1e3, rays / image.trace_seconds * 1e-6,
              image.hits, rays, cl.device().name.c_str());
  return 0;
}

}  // namespace zrak::cli
