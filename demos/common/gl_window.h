// The demos' OpenGL side, without the panel: the GLFW window and its context, GLFW keys as
// the demos' keys, the rendered frame as a texture, and the window's pixels as an image.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "demos/common/input.h"

struct GLFWwindow;

namespace zrak::demo {

// A GLFW window with a current OpenGL context, vsync off: 3.3 core when `gl` is "auto" or
// "3.3" and the driver gives it, else 2.1 (compatibility). Throws zrak::Error, suggesting
// --headless, when there is no display or no such context. Destroying it ends GLFW.
class GlWindow {
 public:
  GlWindow(const std::string& gl, int width, int height, const std::string& title);
  ~GlWindow();
  GlWindow(const GlWindow&) = delete;
  GlWindow& operator=(const GlWindow&) = delete;

  GLFWwindow* get() const { return window_; }
  bool core() const { return core_; }  // 3.3 core (ImGui's OpenGL3 backend), else 2.1 (OpenGL2)
  const std::string& version() const { return version_; }  // "GL_VERSION, GL_RENDERER"

 private:
  GLFWwindow* window_ = nullptr;
  bool core_ = false;
  std::string version_;
};

// GLFW_KEY_* → Key (kUnknown for keys the demos do not use).
Key key_from_glfw(int glfw_key);

// The rendered frame as an RGBA8 texture (linear filtering, clamped): linear float RGB →
// 8-bit sRGB through a table of zrak::encode_srgb8 (the curve per channel is too slow for
// every frame). Needs the current context for its whole life.
class FrameTexture {
 public:
  FrameTexture();
  ~FrameTexture();
  FrameTexture(const FrameTexture&) = delete;
  FrameTexture& operator=(const FrameTexture&) = delete;

  void upload(const std::vector<float>& rgb, int width, int height);
  unsigned int id() const { return texture_; }
  int width() const { return width_; }    // 0 until the first upload
  int height() const { return height_; }

 private:
  static constexpr int kTableSize = 4096;
  std::array<unsigned char, kTableSize> table_{};
  std::vector<unsigned char> rgba_;
  unsigned int texture_ = 0;
  int width_ = 0, height_ = 0;
};

// Writes the window's pixels (the back buffer, before the swap) to `path` as an image.
void write_window_pixels(const std::string& path, int width, int height);

}  // namespace zrak::demo
