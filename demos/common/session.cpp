#include "demos/common/session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include "host/core/timing.h"

namespace zrak::demo {

namespace {

// A progressive frame's passes as one frame: rays and device time add up.
void add_pass(RenderStats& total, const RenderStats& pass) {
  for (int s = 0; s < kStageCount; ++s) total.stage_ms[s] += pass.stage_ms[s];
  total.camera_rays += pass.camera_rays;
  total.secondary_rays += pass.secondary_rays;
  total.shadow_rays += pass.shadow_rays;
  total.max_depth_reached = std::max(total.max_depth_reached, pass.max_depth_reached);
  total.batches += pass.batches;
  total.shade_chunks += pass.shade_chunks;
  total.queue_bytes = pass.queue_bytes;
  total.queue_capacity = pass.queue_capacity;
  total.total_ms += pass.total_ms;
  if (total.devices.size() != pass.devices.size()) {
    total.devices = pass.devices;
  } else {
    for (size_t i = 0; i < total.devices.size(); ++i) {
      total.devices[i].batches += pass.devices[i].batches;
      total.devices[i].camera_rays += pass.devices[i].camera_rays;
      total.devices[i].device_ms += pass.devices[i].device_ms;
    }
  }
}

}  // namespace

Session::Session(const Options& o, const std::string& demo_name) : options_(o) {
  demo_ = make_demo(demo_name, o.model, parse_skinning(o.skinning));
  scene_ = demo_->build();
  controls_.settings = scene_.scene.settings;
  if (!o.size.empty()) {
    int w = 0, h = 0;
    parse_size_option(o.size, w, h);
    controls_.settings.width = w;
    controls_.settings.height = h;
  }
  controls_.camera = FreeCamera::from(scene_.scene.camera);
  controls_.light_mode = light_mode_of(scene_.scene.lights);
  // Speeds and the default area-light size follow the scene's scale.
  Bounds3 b;
  for (const MeshObject& m : scene_.scene.meshes)
    for (const Vec3& p : m.mesh.positions) b.extend(Vec3(m.world_from_object * Vec4(p, 1.0f)));
  for (const Sphere& s : scene_.scene.spheres) {
    b.extend(s.center - Vec3(s.radius));
    b.extend(s.center + Vec3(s.radius));
  }
  const float extent = b.empty() ? 10.0f : std::max(1e-3f, glm::length(b.extent()));
  controls_.speed = 0.25f * extent;
  controls_.light_speed = 0.25f * extent;
  controls_.area_light_size = 0.05f * extent;
  for (const Light& l : scene_.scene.lights)  // an area light's size, when the scene has one
    if (l.type == LightType::kRectangle) {
      controls_.area_light_size = std::sqrt(glm::length(glm::cross(l.edge_u, l.edge_v)));
      break;
    }
  if (!o.script.empty()) script_ = load_script(o.script);
  // On in the window, where a still view should sharpen; off headless, whose frame rates are
  // measurements of one frame's work, unless asked for.
  controls_.progressive = o.progressive > 0 || (o.progressive < 0 && !o.headless);
  passes_ = std::max(1, o.progressive);

  devices_ = std::make_unique<ClContexts>(select_devices(o.device));
  renderer_ = std::make_unique<Renderer>(devices_->get(), scene_.scene);
}

std::string Session::device_summary() const {
  std::string out;
  for (const ClContext* cl : devices_->get()) out += (out.empty() ? "" : "; ") + cl->device().summary();
  return out;
}

double Session::mrays_per_s() const {
  const double rays = double(stats_.camera_rays + stats_.secondary_rays + stats_.shadow_rays);
  return render_ms_ > 0.0 ? rays / (render_ms_ * 1e3) : 0.0;
}

FrameResult Session::frame(int f, double dt, std::vector<std::pair<Key, bool>> presses, HeldInput held,
                           bool rethrow) {
  FrameResult r;
  bool shift_next = false;
  for (const ScriptEvent& e : script_) {
    if (e.kind == ScriptEvent::Kind::kHold && f >= e.frame && f < e.frame + e.frames) held.set(Key(e.key), true);
    if (e.frame != f) continue;
    switch (e.kind) {
      case ScriptEvent::Kind::kKey: presses.emplace_back(Key(e.key), shift_next); shift_next = false; break;
      case ScriptEvent::Kind::kShift: shift_next = true; break;
      case ScriptEvent::Kind::kMouse: held.mouse_dx += e.a.x; held.mouse_dy += e.a.y; break;
      case ScriptEvent::Kind::kCamera: controls_.camera.look_at(e.a, e.b); break;
      case ScriptEvent::Kind::kSet: apply_setting(e.name, e.value); break;
      case ScriptEvent::Kind::kScreenshot: r.screenshot = true; break;
      case ScriptEvent::Kind::kQuit: r.quit = true; break;
      case ScriptEvent::Kind::kHold: break;
    }
  }
  int clip = -1;
  for (const auto& [key, shift] : presses) {
    const KeyActions a = press_key(key, shift, controls_);
    r.quit = r.quit || a.quit;
    r.screenshot = r.screenshot || a.screenshot;
    if (a.clip >= 0) clip = a.clip;
  }
  const bool follows = demo_->camera_follows();
  DemoInput input = apply_held(held, dt, !follows, controls_);
  input.clip = clip;
  time_ += input.dt;
  const double t = time_;

  try {
    const Clock::time_point t0 = Clock::now();
    demo_->update(t, input, scene_);
    if (follows) {
      controls_.camera = FreeCamera::from(scene_.scene.camera);  // free flight resumes from here
    } else {
      const float fov = scene_.scene.camera.fov_y_degrees;
      controls_.camera.fov_y_degrees = fov;
      scene_.scene.camera = controls_.camera.camera();
    }
    renderer_->update_sub_scenes(scene_.scene.sub_scenes, scene_.deforming);
    renderer_->set_instances(scene_.scene.instances);
    renderer_->set_camera(scene_.scene.camera);
    renderer_->set_lights(lights_for_mode(scene_.scene.lights, controls_.light_mode, controls_.area_light_size,
                                          controls_.lights_keep_samples));
    update_ms_ = ms_since(t0);
    const Clock::time_point t1 = Clock::now();
    RenderStats stats;
    std::vector<float> rgb;
    int samples = controls_.settings.samples_per_pixel;
    if (controls_.progressive) {
      // The renderer restarts by itself when the camera, the lights, the instances (the
      // animation) or a setting changed: set_* above were given this frame's.
      for (int pass = 0; pass < passes_; ++pass) {
        RenderStats one;
        rgb = renderer_->accumulate(controls_.settings, &one);
        add_pass(stats, one);
      }
      samples = renderer_->accumulated_samples();
    } else {
      rgb = renderer_->render(controls_.settings, &stats);
    }
    render_ms_ = ms_since(t1);
    stats_ = stats;
    samples_ = samples;
    image_ = std::move(rgb);
    image_w_ = controls_.settings.width;
    image_h_ = controls_.settings.height;
    r.ok = true;
  } catch (const std::exception& e) {
    if (rethrow) throw;
    r.error = e.what();
  }
  return r;
}

void Session::write_csv_header(std::ostream& out) const {
  out << "frame,time_s,update_ms,render_ms";
  for (int s = 0; s < kStageCount; ++s) out << ',' << stage_name(static_cast<Stage>(s)) << "_ms";
  out << ",camera_rays,secondary_rays,shadow_rays,mrays_per_s,samples\n";
}

void Session::write_csv_row(std::ostream& out, int f, double t) const {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%d,%.6f,%.3f,%.3f", f, t, update_ms_, render_ms_);
  out << buf;
  for (int s = 0; s < kStageCount; ++s) {
    std::snprintf(buf, sizeof buf, ",%.3f", stats_.stage_ms[s]);
    out << buf;
  }
  std::snprintf(buf, sizeof buf, ",%zu,%zu,%zu,%.3f,%d\n", stats_.camera_rays, stats_.secondary_rays,
                stats_.shadow_rays, mrays_per_s(), samples_);
  out << buf;
}

void Session::apply_setting(const std::string& name, const std::string& value) {
  RenderSettings& s = controls_.settings;
  if (name == "light") {
    controls_.light_mode = value == "area" ? LightMode::kArea : LightMode::kPoint;
    return;
  }
  const double v = std::stod(value);  // checked by parse_script
  const int i = static_cast<int>(v);
  if (name == "spp") s.samples_per_pixel = std::max(1, i);
  else if (name == "depth") s.max_depth = std::min(kMaxDepth, i);
  else if (name == "area_samples") s.area_light_samples = std::clamp(i, 1, kMaxAreaSamples);
  else if (name == "glossy_samples") s.glossy_samples = std::clamp(i, 1, kMaxGlossySamples);
  else if (name == "tile") s.tile_size = std::clamp(i, 8, 1024);
  else if (name == "speed") controls_.speed = static_cast<float>(v);
  else if (name == "seed") s.seed = static_cast<uint32_t>(v);
}

}  // namespace zrak::demo
