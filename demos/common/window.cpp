#include "demos/common/window.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <GL/gl.h>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl2.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <utility>
#include <vector>

#include "demos/common/gl_window.h"
#include "demos/common/panel.h"
#include "demos/common/session.h"
#include "host/core/image_io.h"
#include "host/core/timing.h"

namespace zrak::demo {

namespace {

// What GLFW's callbacks collect between two polls: key presses (with Shift or not), scroll.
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

// Dear ImGui on the window, with the OpenGL3 backend on a 3.3 core context, else OpenGL2.
// Made after the key and scroll callbacks are set: ImGui's GLFW backend chains them.
class ImGuiLayer {
 public:
  explicit ImGuiLayer(const GlWindow& gw) : core_(gw.core()) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(gw.get(), true);
    if (core_) ImGui_ImplOpenGL3_Init("#version 330 core");
    else ImGui_ImplOpenGL2_Init();
  }
  ~ImGuiLayer() {
    if (core_) ImGui_ImplOpenGL3_Shutdown();
    else ImGui_ImplOpenGL2_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  void new_frame() const {
    if (core_) ImGui_ImplOpenGL3_NewFrame();
    else ImGui_ImplOpenGL2_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
  }
  void render_draw_data() const {
    if (core_) ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    else ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
  }

 private:
  bool core_;
};

// The window's frame loop over a session: input, the frame, the texture, the panel,
// screenshots and the frame-rate log.
class WindowLoop {
 public:
  WindowLoop(const Options& o, const std::string& demo_name, const GlWindow& gw, Session& session)
      : o_(o), demo_name_(demo_name), gw_(gw), session_(session) {
    g_events = &events_;
    glfwSetKeyCallback(gw_.get(), on_key);
    glfwSetScrollCallback(gw_.get(), on_scroll);
    imgui_.emplace(gw_);
    texture_.emplace();
    if (o_.fps_log) {
      std::filesystem::create_directories(o_.out);
      csv_.open((std::filesystem::path(o_.out) / "frames.csv").string());
      session_.write_csv_header(csv_);
    }
  }
  ~WindowLoop() {
    texture_.reset();
    imgui_.reset();
    g_events = nullptr;
  }
  WindowLoop(const WindowLoop&) = delete;
  WindowLoop& operator=(const WindowLoop&) = delete;

  // Runs until the window closes, a quit or --frames N; prints the frame count and rate.
  void run() {
    last_ = Clock::now();
    int frame = 0;
    for (; !glfwWindowShouldClose(gw_.get()) && (o_.frames <= 0 || frame < o_.frames); ++frame) {
      if (!step(frame)) {
        ++frame;
        break;
      }
    }
    std::printf("  %d frames, %.2f FPS at the end\n", frame, fps_);
    std::fflush(stdout);
  }

 private:
  // One frame; false when it asked to quit.
  bool step(int frame) {
    events_.presses.clear();
    events_.scroll = 0.0f;
    glfwPollEvents();
    const double real_dt = tick(frame);
    const double dt = frame == 0 ? 0.0 : (o_.dt > 0.0 ? o_.dt : std::min(real_dt, 0.25));
    const HeldInput held = poll_held();

    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(gw_.get(), &fb_w, &fb_h);
    if (panel_.follow_window && fb_w > 0 && fb_h > 0) {
      Controls& controls = session_.controls();
      controls.settings.width = std::max(8, static_cast<int>(fb_w * panel_.render_scale));
      controls.settings.height = std::max(8, static_cast<int>(fb_h * panel_.render_scale));
    }

    const FrameResult r = session_.frame(frame, dt, events_.presses, held, /*rethrow=*/false);
    show(r, frame);
    draw(fb_w, fb_h);
    if ((r.screenshot || panel_.screenshot) && session_.image_width() > 0) {
      panel_.screenshot = false;
      screenshot(frame, fb_w, fb_h);
    }
    glfwSwapBuffers(gw_.get());
    if (o_.fps_log) log_fps(real_dt);
    return !(r.quit || panel_.quit);
  }

  // Seconds since the previous frame; updates the smoothed frame rate.
  double tick(int frame) {
    const Clock::time_point now = Clock::now();
    const double real_dt = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    if (frame > 1 && real_dt > 0.0) fps_ = fps_ == 0.0 ? 1.0 / real_dt : 0.9 * fps_ + 0.1 / real_dt;
    return real_dt;
  }

  // The keys down (unless the panel has the keyboard) and the mouse look: a drag with either
  // button that started outside the panel.
  HeldInput poll_held() {
    GLFWwindow* window = gw_.get();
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
    if (button && !looking_ && !io.WantCaptureMouse) looking_ = true;
    if (!button) looking_ = false;
    if (looking_) {
      held.mouse_dx = static_cast<float>(mx - last_x_);
      held.mouse_dy = static_cast<float>(my - last_y_);
    }
    last_x_ = mx;
    last_y_ = my;
    held.scroll = events_.scroll;
    return held;
  }

  // A good frame goes to the texture (and frames.csv); a failed one to the panel and stderr.
  void show(const FrameResult& r, int frame) {
    if (r.ok) {
      error_.clear();
      texture_->upload(session_.image(), session_.image_width(), session_.image_height());
      if (csv_.is_open()) session_.write_csv_row(csv_, frame, session_.time());
    } else {
      error_ = r.error;
      std::fprintf(stderr, "zrak-%s: frame %d failed: %s\n", demo_name_.c_str(), frame, r.error.c_str());
    }
  }

  // The frame letterboxed, the panel and the help, into the back buffer.
  void draw(int fb_w, int fb_h) {
    imgui_->new_frame();
    if (texture_->width() > 0) draw_letterboxed(texture_->id(), texture_->width(), texture_->height());
    draw_panel(session_, demo_name_, gw_.version(), panel_, error_, fps_);
    if (session_.controls().help) draw_help();
    ImGui::Render();
    glViewport(0, 0, fb_w, fb_h);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    imgui_->render_draw_data();
  }

  // OUT/screenshot_NNNN.png (the rendered image) and OUT/window_NNNN.png (the back buffer).
  void screenshot(int frame, int fb_w, int fb_h) {
    try {
      std::filesystem::create_directories(o_.out);
      const std::string path = frame_file(o_.out, "screenshot", frame);
      write_image(path, session_.image_width(), session_.image_height(), session_.image());
      write_window_pixels(frame_file(o_.out, "window", frame), fb_w, fb_h);
      std::printf("  frame %d: screenshot %s\n", frame, path.c_str());
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  }

  // --fps-log: a line per second of frames.
  void log_fps(double real_dt) {
    log_clock_ += real_dt;
    ++log_frames_;
    if (log_clock_ >= 1.0) {
      std::printf("  %.2f FPS: update %.2f ms, render %.2f ms, %.2f Mrays/s\n", log_frames_ / log_clock_,
                  session_.update_ms(), session_.render_ms(), session_.mrays_per_s());
      log_clock_ = 0.0;
      log_frames_ = 0;
    }
  }

  const Options& o_;
  const std::string& demo_name_;
  const GlWindow& gw_;
  Session& session_;
  WindowEvents events_;
  std::optional<ImGuiLayer> imgui_;
  std::optional<FrameTexture> texture_;  // made after ImGui, deleted before it (as it was)
  std::ofstream csv_;
  PanelState panel_;
  std::string error_;
  double fps_ = 0.0, log_clock_ = 0.0;
  int log_frames_ = 0;
  Clock::time_point last_;  // the previous frame's start
  double last_x_ = 0.0, last_y_ = 0.0;
  bool looking_ = false;
};

}  // namespace

int run_window(const Options& o, const std::string& demo_name) {
  // The window first: no display fails at once, before the scene is built.
  int w0 = 640, h0 = 480;
  if (!o.size.empty()) parse_size_option(o.size, w0, h0);
  const GlWindow gw(o.gl, w0, h0, "zrak — " + demo_name);

  Session session(o, demo_name);
  if (o.size.empty()) glfwSetWindowSize(gw.get(), session.controls().settings.width, session.controls().settings.height);
  glfwSetWindowTitle(gw.get(), ("zrak — " + demo_name + " — " + session.devices().names()).c_str());

  WindowLoop loop(o, demo_name, gw, session);
  std::printf("zrak-%s: %s\n  device: %s\n  OpenGL %s (%s path, ImGui %s backend)\n", demo_name.c_str(),
              session.demo().description().c_str(), session.device_summary().c_str(), gw.version().c_str(),
              gw.core() ? "3.3 core" : "2.1", gw.core() ? "OpenGL3" : "OpenGL2");
  std::fflush(stdout);
  loop.run();
  return 0;
}

}  // namespace zrak::demo
