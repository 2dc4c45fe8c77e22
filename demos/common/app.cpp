#include "demos/common/app.h"

#include <CLI/CLI.hpp>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <GL/gl.h>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl2.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string_view>
#include <vector>

#include "demos/common/demo.h"
#include "demos/common/input.h"
#include "demos/common/script.h"
#include "host/cl/context.h"
#include "host/core/check.h"
#include "host/core/image_io.h"
#include "host/render/renderer.h"

namespace zrak::demo {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Options {
  std::string device, size, out, script, model, gl = "auto";
  bool headless = false, fps_log = false;
  int frames = 0;  // 0: headless 30, window until closed
  double dt = 0.0; // 0: headless 1/30 s, window real time
};

bool parse_side(std::string_view s, int& out) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && out >= 1 && out <= 16384;
}

bool parse_size(const std::string& s, int& w, int& h) {
  const size_t x = s.find_first_of("xX");
  if (x == std::string::npos) return parse_side(s, w) && parse_side(s, h);
  return parse_side(std::string_view(s).substr(0, x), w) && parse_side(std::string_view(s).substr(x + 1), h);
}

std::string frame_file(const std::string& dir, const char* stem, int frame) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%04d.png", stem, frame);
  return (std::filesystem::path(dir) / name).string();
}

// --- The frame loop shared by the window and the headless run ----------------------------

struct FrameResult {
  bool quit = false;
  bool screenshot = false;
  bool ok = false;  // the frame rendered (else `error` says why)
  std::string error;
};

class Session {
 public:
  Session(const Options& o, const std::string& demo_name) : options_(o) {
    demo_ = make_demo(demo_name, o.model);
    scene_ = demo_->build();
    controls_.settings = scene_.scene.settings;
    if (!o.size.empty()) {
      int w = 0, h = 0;
      if (!parse_size(o.size, w, h)) throw Error("--size '" + o.size + "' is not WxH with sides 1..16384");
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

    cl_ = std::make_unique<ClContext>(select_device(o.device));
    renderer_ = std::make_unique<Renderer>(*cl_, scene_.scene);
  }

  Demo& demo() { return *demo_; }
  Controls& controls() { return controls_; }
  const ClContext& cl() const { return *cl_; }
  const std::vector<float>& image() const { return image_; }
  int image_width() const { return image_w_; }
  int image_height() const { return image_h_; }
  const RenderStats& stats() const { return stats_; }
  double time() const { return time_; }
  double update_ms() const { return update_ms_; }
  double render_ms() const { return render_ms_; }
  double mrays_per_s() const {
    const double rays = double(stats_.camera_rays + stats_.secondary_rays + stats_.shadow_rays);
    return render_ms_ > 0.0 ? rays / (render_ms_ * 1e3) : 0.0;
  }

  // Frame f, dt seconds after the previous one (the animation's clock advances by dt unless
  // paused). `presses`: keys pressed this frame (with Shift held or not); `held`: what is
  // down now.
  FrameResult frame(int f, double dt, std::vector<std::pair<Key, bool>> presses, HeldInput held, bool rethrow) {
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
      renderer_->set_instances(scene_.scene.instances);
      renderer_->set_camera(scene_.scene.camera);
      renderer_->set_lights(lights_for_mode(scene_.scene.lights, controls_.light_mode, controls_.area_light_size,
                                            controls_.lights_keep_samples));
      update_ms_ = ms_since(t0);
      const Clock::time_point t1 = Clock::now();
      RenderStats stats;
      std::vector<float> rgb = renderer_->render(controls_.settings, &stats);
      render_ms_ = ms_since(t1);
      stats_ = stats;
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

  void write_csv_header(std::ostream& out) const {
    out << "frame,time_s,update_ms,render_ms";
    for (int s = 0; s < kStageCount; ++s) out << ',' << stage_name(static_cast<Stage>(s)) << "_ms";
    out << ",camera_rays,secondary_rays,shadow_rays,mrays_per_s\n";
  }
  void write_csv_row(std::ostream& out, int f, double t) const {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%d,%.6f,%.3f,%.3f", f, t, update_ms_, render_ms_);
    out << buf;
    for (int s = 0; s < kStageCount; ++s) {
      std::snprintf(buf, sizeof buf, ",%.3f", stats_.stage_ms[s]);
      out << buf;
    }
    std::snprintf(buf, sizeof buf, ",%zu,%zu,%zu,%.3f\n", stats_.camera_rays, stats_.secondary_rays,
                  stats_.shadow_rays, mrays_per_s());
    out << buf;
  }

 private:
  void apply_setting(const std::string& name, const std::string& value) {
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

  Options options_;
  std::unique_ptr<Demo> demo_;
  AnimatedScene scene_;
  std::unique_ptr<ClContext> cl_;
  std::unique_ptr<Renderer> renderer_;
  Controls controls_;
  std::vector<ScriptEvent> script_;
  std::vector<float> image_;
  int image_w_ = 0, image_h_ = 0;
  RenderStats stats_;
  double update_ms_ = 0.0, render_ms_ = 0.0;
  double time_ = 0.0;
};

// --- Headless ------------------------------------------------------------------------------

int run_headless(const Options& o, const std::string& demo_name) {
  Session session(o, demo_name);
  const int frames = o.frames > 0 ? o.frames : 30;
  const double dt = o.dt > 0.0 ? o.dt : 1.0 / 30.0;
  std::filesystem::create_directories(o.out);
  const std::string csv_path = (std::filesystem::path(o.out) / "frames.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) throw Error(csv_path + ": cannot write");
  session.write_csv_header(csv);
  const RenderSettings& s = session.controls().settings;
  std::printf("zrak-%s: %s\n  device: %s\n  %d frames at %dx%d, %.4f s apart, into %s\n", demo_name.c_str(),
              session.demo().description().c_str(), session.cl().device().summary().c_str(), frames, s.width,
              s.height, dt, o.out.c_str());
  std::fflush(stdout);
  double update_total = 0.0, render_total = 0.0;
  int done = 0;
  const Clock::time_point start = Clock::now();
  for (int f = 0; f < frames; ++f) {
    const FrameResult r = session.frame(f, f == 0 ? 0.0 : dt, {}, HeldInput{}, /*rethrow=*/true);
    const double t = session.time();
    write_image(frame_file(o.out, "frame", f), session.image_width(), session.image_height(), session.image());
    if (r.screenshot)
      write_image(frame_file(o.out, "screenshot", f), session.image_width(), session.image_height(), session.image());
    session.write_csv_row(csv, f, t);
    update_total += session.update_ms();
    render_total += session.render_ms();
    ++done;
    if (o.fps_log)
      std::printf("  frame %4d: update %.2f ms, render %.2f ms (%.2f FPS), %.2f Mrays/s\n", f, session.update_ms(),
                  session.render_ms(), 1e3 / std::max(1e-6, session.update_ms() + session.render_ms()),
                  session.mrays_per_s());
    if (r.quit) break;
  }
  csv.close();
  if (!csv) throw Error(csv_path + ": cannot write");
  const double wall = ms_since(start);
  std::printf("  %d frames in %.2f s (with PNG writes): update %.2f ms + render %.2f ms per frame = %.2f FPS\n", done,
              wall / 1e3, update_total / done, render_total / done, 1e3 * done / std::max(1e-6, update_total + render_total));
  std::printf("  wrote %s and %d frame_NNNN.png\n", csv_path.c_str(), done);
  return 0;
}

// --- Window --------------------------------------------------------------------------------

std::string g_glfw_error;

Key key_from_glfw(int k) {
  if (k >= GLFW_KEY_0 && k <= GLFW_KEY_9) return Key(static_cast<int>(Key::k0) + (k - GLFW_KEY_0));
  switch (k) {
    case GLFW_KEY_W: return Key::kW;
    case GLFW_KEY_A: return Key::kA;
    case GLFW_KEY_S: return Key::kS;
    case GLFW_KEY_D: return Key::kD;
    case GLFW_KEY_Q: return Key::kQ;
    case GLFW_KEY_E: return Key::kE;
    case GLFW_KEY_I: return Key::kI;
    case GLFW_KEY_J: return Key::kJ;
    case GLFW_KEY_K: return Key::kK;
    case GLFW_KEY_L: return Key::kL;
    case GLFW_KEY_U: return Key::kU;
    case GLFW_KEY_O: return Key::kO;
    case GLFW_KEY_C: return Key::kC;
    case GLFW_KEY_T: return Key::kT;
    case GLFW_KEY_X: return Key::kX;
    case GLFW_KEY_H: return Key::kH;
    case GLFW_KEY_P: return Key::kP;
    case GLFW_KEY_LEFT_BRACKET: return Key::kLeftBracket;
    case GLFW_KEY_RIGHT_BRACKET: return Key::kRightBracket;
    case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: return Key::kMinus;
    case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: return Key::kEqual;
    case GLFW_KEY_COMMA: return Key::kComma;
    case GLFW_KEY_PERIOD: return Key::kPeriod;
    case GLFW_KEY_TAB: return Key::kTab;
    case GLFW_KEY_ESCAPE: return Key::kEscape;
    case GLFW_KEY_F1: return Key::kF1;
    case GLFW_KEY_F12: return Key::kF12;
    case GLFW_KEY_UP: return Key::kUp;
    case GLFW_KEY_DOWN: return Key::kDown;
    case GLFW_KEY_LEFT: return Key::kLeft;
    case GLFW_KEY_RIGHT: return Key::kRight;
    case GLFW_KEY_LEFT_SHIFT: return Key::kLeftShift;
    case GLFW_KEY_RIGHT_SHIFT: return Key::kRightShift;
    case GLFW_KEY_SPACE: return Key::kSpace;
    default: return Key::kUnknown;
  }
}

struct WindowEvents {
  std::vector<std::pair<Key, bool>> presses;
  float scroll = 0.0f;
};
WindowEvents* g_events = nullptr;

void on_key(GLFWwindow*, int key, int, int action, int mods) {
  if (!g_events || action != GLFW_PRESS || ImGui::GetCurrentContext() == nullptr) return;
  if (ImGui::GetIO().WantCaptureKeyboard) return;
  const Key k = key_from_glfw(key);
  if (k != Key::kUnknown) g_events->presses.emplace_back(k, (mods & GLFW_MOD_SHIFT) != 0);
}

void on_scroll(GLFWwindow*, double, double dy) {
  if (!g_events || ImGui::GetCurrentContext() == nullptr || ImGui::GetIO().WantCaptureMouse) return;
  g_events->scroll += static_cast<float>(dy);
}

// Linear float RGB → 8-bit sRGB RGBA through a table.
class SrgbEncoder {
 public:
  SrgbEncoder() {
    for (int i = 0; i < kSize; ++i) {
      const double x = double(i) / (kSize - 1);
      const double s = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
      table_[i] = static_cast<unsigned char>(std::lround(std::clamp(s, 0.0, 1.0) * 255.0));
    }
  }
  void encode(const std::vector<float>& rgb, std::vector<unsigned char>& rgba) const {
    const size_t n = rgb.size() / 3;
    rgba.resize(n * 4);
    for (size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        const float v = rgb[3 * i + c];
        const int idx = v > 0.0f ? static_cast<int>(std::min(v, 1.0f) * (kSize - 1) + 0.5f) : 0;  // NaN → 0
        rgba[4 * i + c] = table_[idx];
      }
      rgba[4 * i + 3] = 255;
    }
  }

 private:
  static constexpr int kSize = 4096;
  std::array<unsigned char, kSize> table_{};
};

double srgb_to_linear(unsigned char c) {
  const double s = c / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

// The window's pixels (the back buffer, before the swap) as linear RGB, rows top to bottom.
void write_window_pixels(const std::string& path, int w, int h) {
  std::vector<unsigned char> px(static_cast<size_t>(w) * h * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, px.data());
  std::vector<float> rgb(px.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w * 3; ++x)
      rgb[static_cast<size_t>(y) * w * 3 + x] = static_cast<float>(srgb_to_linear(px[static_cast<size_t>(h - 1 - y) * w * 3 + x]));
  write_image(path, w, h, rgb);
}

struct GlWindow {
  GLFWwindow* window = nullptr;
  bool core = false;  // 3.3 core (ImGui's OpenGL3 backend), else 2.1 (OpenGL2 backend)
  std::string version;
};

GlWindow open_window(const Options& o, int width, int height, const std::string& title) {
  const std::string no_window = "cannot open a window";
  const std::string hint = "; no display? run with --headless --frames N --out DIR";
  glfwSetErrorCallback([](int, const char* d) { g_glfw_error = d ? d : "unknown GLFW error"; });
  if (!glfwInit()) throw Error(no_window + " (GLFW: " + g_glfw_error + ")" + hint);
  GlWindow w;
  if (o.gl == "auto" || o.gl == "3.3") {
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    w.window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    w.core = w.window != nullptr;
    if (!w.window && o.gl == "3.3") {
      glfwTerminate();
      throw Error(no_window + " with OpenGL 3.3 core (GLFW: " + g_glfw_error + "); try --gl 2.1" + hint);
    }
  }
  if (!w.window) {
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    w.window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!w.window) {
      const std::string why = g_glfw_error;
      glfwTerminate();
      throw Error(no_window + " with OpenGL 3.3 core or 2.1 (GLFW: " + why + ")" + hint);
    }
  }
  glfwMakeContextCurrent(w.window);
  glfwSwapInterval(0);
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  w.version = std::string(v ? v : "?") + ", " + (r ? r : "?");
  return w;
}

void draw_help() {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("Help (H)", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg)) {
    for (const ControlHelp& row : control_help()) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row.keys);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row.action);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

struct PanelState {
  bool follow_window = false;
  float render_scale = 0.5f;
  bool screenshot = false, quit = false;
  std::vector<float> frame_ms;  // recent frame times
};

void draw_panel(Session& s, const std::string& demo_name, const std::string& gl_version, PanelState& p,
                const std::string& error, double fps) {
  Controls& c = s.controls();
  RenderSettings& rs = c.settings;
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin("zrak", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
  ImGui::TextWrapped("%s: %s", demo_name.c_str(), s.demo().description().c_str());
  ImGui::PopTextWrapPos();
  ImGui::Text("device: %s", s.cl().device().name.c_str());
  ImGui::Text("GL %s", gl_version.substr(0, gl_version.find(',')).c_str());
  ImGui::Separator();
  ImGui::Text("%.2f FPS   update %.2f ms   render %.2f ms", fps, s.update_ms(), s.render_ms());
  ImGui::Text("%.2f Mrays/s   %dx%d", s.mrays_per_s(), s.image_width(), s.image_height());
  const RenderStats& st = s.stats();
  ImGui::Text("rays: %zu camera, %zu secondary, %zu shadow", st.camera_rays, st.secondary_rays, st.shadow_rays);
  if (ImGui::CollapsingHeader("ms per stage", ImGuiTreeNodeFlags_DefaultOpen) && ImGui::BeginTable("stages", 2)) {
    for (int i = 0; i < kStageCount; ++i) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(stage_name(static_cast<Stage>(i)));
      ImGui::TableNextColumn();
      ImGui::Text("%8.2f ms", st.stage_ms[i]);
    }
    ImGui::EndTable();
  }
  if (!error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.35f, 0.3f, 1.0f));
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::Text("frame failed: %s", error.c_str());
    ImGui::PopTextWrapPos();
    ImGui::PopStyleColor();
  }
  if (!ImGui::CollapsingHeader("settings (keys: H)")) {
    ImGui::End();
    return;
  }
  int mode = c.light_mode == LightMode::kPoint ? 0 : 1;
  ImGui::Text("light (T):");
  ImGui::SameLine();
  ImGui::RadioButton("point", &mode, 0);
  ImGui::SameLine();
  ImGui::RadioButton("area", &mode, 1);
  c.light_mode = mode == 0 ? LightMode::kPoint : LightMode::kArea;
  ImGui::SliderInt("depth ([ ])", &rs.max_depth, 0, kMaxDepth);
  ImGui::SliderInt("area samples (- =)", &rs.area_light_samples, 1, kMaxAreaSamples, "%d", ImGuiSliderFlags_Logarithmic);
  ImGui::Checkbox("lights keep their own sample counts", &c.lights_keep_samples);
  ImGui::SliderInt("glossy samples (, .)", &rs.glossy_samples, 1, kMaxGlossySamples, "%d", ImGuiSliderFlags_Logarithmic);
  bool aa = rs.samples_per_pixel > 1;
  if (ImGui::Checkbox("anti-aliasing (X)", &aa)) rs.samples_per_pixel = aa ? kAntiAliasSpp : 1;
  ImGui::SliderInt("samples per pixel", &rs.samples_per_pixel, 1, 64, "%d", ImGuiSliderFlags_Logarithmic);
  int tile = 0;
  for (size_t i = 0; i < kTileSizes.size(); ++i)
    if (kTileSizes[i] <= rs.tile_size) tile = static_cast<int>(i);
  const char* tiles[] = {"8", "16", "32", "64", "128", "256", "512", "1024"};
  if (ImGui::Combo("tile size (Tab)", &tile, tiles, IM_ARRAYSIZE(tiles))) rs.tile_size = kTileSizes[tile];
  ImGui::Checkbox("jitter 1 spp", &rs.jitter);
  int seed = static_cast<int>(rs.seed);
  if (ImGui::InputInt("seed", &seed)) rs.seed = static_cast<uint32_t>(std::max(0, seed));
  ImGui::SliderFloat("min weight", &rs.min_weight, 0.0f, 0.1f, "%.4f", ImGuiSliderFlags_Logarithmic);
  ImGui::ColorEdit3("ambient", &rs.ambient.x, ImGuiColorEditFlags_Float);
  ImGui::ColorEdit3("background", &rs.background.x, ImGuiColorEditFlags_Float);
  ImGui::Separator();
  ImGui::Checkbox("follow window", &p.follow_window);
  if (p.follow_window) {
    ImGui::SliderFloat("render scale", &p.render_scale, 0.1f, 1.0f);
  } else {
    int size[2] = {rs.width, rs.height};
    if (ImGui::InputInt2("render size", size)) {
      rs.width = std::clamp(size[0], 8, 16384);
      rs.height = std::clamp(size[1], 8, 16384);
    }
  }
  ImGui::SliderFloat("camera speed (wheel)", &c.speed, 1e-3f, 1e4f, "%.3f", ImGuiSliderFlags_Logarithmic);
  ImGui::SliderFloat("light speed", &c.light_speed, 1e-3f, 1e4f, "%.3f", ImGuiSliderFlags_Logarithmic);
  ImGui::SliderFloat("area light size", &c.area_light_size, 1e-3f, 1e3f, "%.3f", ImGuiSliderFlags_Logarithmic);
  ImGui::Checkbox("pause the animation (Space)", &c.paused);
  ImGui::SameLine();
  ImGui::Text("t = %.2f s", s.time());
  if (s.demo().camera_follows()) ImGui::TextUnformatted("camera: follows the demo");
  ImGui::Text("camera: %.2f %.2f %.2f", c.camera.position.x, c.camera.position.y, c.camera.position.z);
  if (ImGui::Button("screenshot (P)")) p.screenshot = true;
  ImGui::SameLine();
  if (ImGui::Button("help (H)")) c.help = !c.help;
  ImGui::SameLine();
  if (ImGui::Button("quit (Esc)")) p.quit = true;
  ImGui::End();
}

int run_window(const Options& o, const std::string& demo_name) {
  // The window first: no display fails at once, before the scene is built.
  int w0 = 640, h0 = 480;
  if (!o.size.empty() && !parse_size(o.size, w0, h0))
    throw Error("--size '" + o.size + "' is not WxH with sides 1..16384");
  GlWindow gw = open_window(o, w0, h0, "zrak — " + demo_name);
  GLFWwindow* window = gw.window;
  struct Cleanup {
    GLFWwindow* w;
    ~Cleanup() {
      glfwDestroyWindow(w);
      glfwTerminate();
    }
  } cleanup{window};

  Session session(o, demo_name);
  Controls& controls = session.controls();
  if (o.size.empty()) glfwSetWindowSize(window, controls.settings.width, controls.settings.height);
  glfwSetWindowTitle(window, ("zrak — " + demo_name + " — " + session.cl().device().name).c_str());

  WindowEvents events;
  g_events = &events;
  glfwSetKeyCallback(window, on_key);
  glfwSetScrollCallback(window, on_scroll);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);  // chains the callbacks above
  if (gw.core) ImGui_ImplOpenGL3_Init("#version 330 core");
  else ImGui_ImplOpenGL2_Init();
  std::printf("zrak-%s: %s\n  device: %s\n  OpenGL %s (%s path, ImGui %s backend)\n", demo_name.c_str(),
              session.demo().description().c_str(), session.cl().device().summary().c_str(), gw.version.c_str(),
              gw.core ? "3.3 core" : "2.1", gw.core ? "OpenGL3" : "OpenGL2");
  std::fflush(stdout);

  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  int tex_w = 0, tex_h = 0;
  SrgbEncoder encoder;
  std::vector<unsigned char> rgba;

  std::ofstream csv;
  if (o.fps_log) {
    std::filesystem::create_directories(o.out);
    csv.open((std::filesystem::path(o.out) / "frames.csv").string());
    session.write_csv_header(csv);
  }

  PanelState panel;
  std::string error;
  double fps = 0.0, log_clock = 0.0;
  int log_frames = 0;
  Clock::time_point last = Clock::now();
  double last_x = 0.0, last_y = 0.0;
  bool looking = false;
  int frame = 0;
  for (; !glfwWindowShouldClose(window) && (o.frames <= 0 || frame < o.frames); ++frame) {
    events.presses.clear();
    events.scroll = 0.0f;
    glfwPollEvents();
    const Clock::time_point now = Clock::now();
    const double real_dt = std::chrono::duration<double>(now - last).count();
    last = now;
    const double dt = frame == 0 ? 0.0 : (o.dt > 0.0 ? o.dt : std::min(real_dt, 0.25));
    if (frame > 1 && real_dt > 0.0) fps = fps == 0.0 ? 1.0 / real_dt : 0.9 * fps + 0.1 / real_dt;

    const ImGuiIO& io = ImGui::GetIO();
    HeldInput held;
    if (!io.WantCaptureKeyboard)
      for (int k = GLFW_KEY_SPACE; k <= GLFW_KEY_LAST; ++k) {
        const Key key = key_from_glfw(k);
        if (key != Key::kUnknown && glfwGetKey(window, k) == GLFW_PRESS) held.set(key, true);
      }
    double mx = 0.0, my = 0.0;
    glfwGetCursorPos(window, &mx, &my);
    const bool button = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS ||
                        glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    if (button && !looking && !io.WantCaptureMouse) looking = true;
    if (!button) looking = false;
    if (looking) {
      held.mouse_dx = static_cast<float>(mx - last_x);
      held.mouse_dy = static_cast<float>(my - last_y);
    }
    last_x = mx;
    last_y = my;
    held.scroll = events.scroll;

    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(window, &fb_w, &fb_h);
    if (panel.follow_window && fb_w > 0 && fb_h > 0) {
      controls.settings.width = std::max(8, static_cast<int>(fb_w * panel.render_scale));
      controls.settings.height = std::max(8, static_cast<int>(fb_h * panel.render_scale));
    }

    const FrameResult r = session.frame(frame, dt, events.presses, held, /*rethrow=*/false);
    const double t = session.time();
    if (r.ok) {
      error.clear();
      encoder.encode(session.image(), rgba);
      glBindTexture(GL_TEXTURE_2D, texture);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      if (tex_w != session.image_width() || tex_h != session.image_height()) {
        tex_w = session.image_width();
        tex_h = session.image_height();
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, tex_w, tex_h, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
      } else {
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, tex_w, tex_h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
      }
      if (csv.is_open()) session.write_csv_row(csv, frame, t);
    } else {
      error = r.error;
      std::fprintf(stderr, "zrak-%s: frame %d failed: %s\n", demo_name.c_str(), frame, r.error.c_str());
    }

    if (gw.core) ImGui_ImplOpenGL3_NewFrame();
    else ImGui_ImplOpenGL2_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (tex_w > 0) {  // the frame, letterboxed to the window
      const ImVec2 ds = ImGui::GetIO().DisplaySize;
      const float scale = std::min(ds.x / tex_w, ds.y / tex_h);
      const ImVec2 size(tex_w * scale, tex_h * scale);
      const ImVec2 p0((ds.x - size.x) * 0.5f, (ds.y - size.y) * 0.5f);
      ImGui::GetBackgroundDrawList()->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture)), p0,
                                               ImVec2(p0.x + size.x, p0.y + size.y));
    }
    draw_panel(session, demo_name, gw.version, panel, error, fps);
    if (controls.help) draw_help();
    ImGui::Render();
    glViewport(0, 0, fb_w, fb_h);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    if (gw.core) ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    else ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());

    if ((r.screenshot || panel.screenshot) && session.image_width() > 0) {
      panel.screenshot = false;
      try {
        std::filesystem::create_directories(o.out);
        const std::string path = frame_file(o.out, "screenshot", frame);
        write_image(path, session.image_width(), session.image_height(), session.image());
        write_window_pixels(frame_file(o.out, "window", frame), fb_w, fb_h);
        std::printf("  frame %d: screenshot %s\n", frame, path.c_str());
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    glfwSwapBuffers(window);

    if (o.fps_log) {
      log_clock += real_dt;
      ++log_frames;
      if (log_clock >= 1.0) {
        std::printf("  %.2f FPS: update %.2f ms, render %.2f ms, %.2f Mrays/s\n", log_frames / log_clock,
                    session.update_ms(), session.render_ms(), session.mrays_per_s());
        log_clock = 0.0;
        log_frames = 0;
      }
    }
    if (r.quit || panel.quit) {
      ++frame;
      break;
    }
  }
  std::printf("  %d frames, %.2f FPS at the end\n", frame, fps);
  std::fflush(stdout);

  glDeleteTextures(1, &texture);
  if (gw.core) ImGui_ImplOpenGL3_Shutdown();
  else ImGui_ImplOpenGL2_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  g_events = nullptr;
  return 0;
}

}  // namespace

int run_demo_app(int argc, char** argv, const std::string& demo_name) {
  Options o;
  std::string footer = "\nControls (window; H shows them):\n";
  for (const ControlHelp& row : control_help()) {
    char line[160];
    std::snprintf(line, sizeof line, "  %-16s %s\n", row.keys, row.action);
    footer += line;
  }
  CLI::App app{"zrak-" + demo_name + " — an interactive zrak demo (a window, or --headless)"};
  app.footer(footer);
  app.add_option("--device", o.device, "Device index or name substring (default: ZRAK_DEVICE, then the first GPU)");
  app.add_option("--size", o.size, "Render size WxH (default: the demo's)");
  app.add_flag("--headless", o.headless, "No window: render --frames N to --out DIR");
  app.add_option("--frames", o.frames, "Frames to render (headless: default 30; window: quit after N)")
      ->check(CLI::Range(1, 10000000));
  app.add_option("--out", o.out, "Directory for frames, frames.csv and screenshots (default out/" + demo_name + ")");
  app.add_option("--script", o.script, "Scripted input (format: demos/common/script.h)");
  app.add_option("--model", o.model, "robot: an MS3D or glTF character instead of RobotExpressive");
  app.add_flag("--fps-log", o.fps_log, "Print the frame rate per frame (headless) or second (window; also OUT/frames.csv)");
  app.add_option("--dt", o.dt, "Seconds between frames (headless default 1/30; window default: real time)")
      ->check(CLI::Range(1e-6, 10.0));
  app.add_option("--gl", o.gl, "Window OpenGL: auto (3.3 core, else 2.1), 3.3 or 2.1")
      ->check(CLI::IsMember({"auto", "3.3", "2.1"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (o.out.empty()) o.out = "out/" + demo_name;
  try {
    return o.headless ? run_headless(o, demo_name) : run_window(o, demo_name);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "zrak-%s: %s\n", demo_name.c_str(), e.what());
    return 1;
  }
}

}  // namespace zrak::demo
