#include "demos/common/gl_window.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <GL/gl.h>

#include <algorithm>

#include "host/core/check.h"
#include "host/core/image_io.h"

namespace zrak::demo {

namespace {

std::string g_glfw_error;

}  // namespace

GlWindow::GlWindow(const std::string& gl, int width, int height, const std::string& title) {
  const std::string no_window = "cannot open a window";
  const std::string hint = "; no display? run with --headless --frames N --out DIR";
  glfwSetErrorCallback([](int, const char* d) { g_glfw_error = d ? d : "unknown GLFW error"; });
  if (!glfwInit()) throw Error(no_window + " (GLFW: " + g_glfw_error + ")" + hint);
  if (gl == "auto" || gl == "3.3") {
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    core_ = window_ != nullptr;
    if (!window_ && gl == "3.3") {
      glfwTerminate();
      throw Error(no_window + " with OpenGL 3.3 core (GLFW: " + g_glfw_error + "); try --gl 2.1" + hint);
    }
  }
  if (!window_) {
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) {
      const std::string why = g_glfw_error;
      glfwTerminate();
      throw Error(no_window + " with OpenGL 3.3 core or 2.1 (GLFW: " + why + ")" + hint);
    }
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(0);
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  version_ = std::string(v ? v : "?") + ", " + (r ? r : "?");
}

GlWindow::~GlWindow() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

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

FrameTexture::FrameTexture() {
  for (int i = 0; i < kTableSize; ++i) table_[i] = encode_srgb8(static_cast<float>(i) / (kTableSize - 1));
  GLuint texture = 0;
  glGenTextures(1, &texture);
  texture_ = texture;
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

FrameTexture::~FrameTexture() {
  const GLuint texture = texture_;
  glDeleteTextures(1, &texture);
}

void FrameTexture::upload(const std::vector<float>& rgb, int width, int height) {
  const size_t n = rgb.size() / 3;
  rgba_.resize(n * 4);
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const float v = rgb[3 * i + c];
      const int idx = v > 0.0f ? static_cast<int>(std::min(v, 1.0f) * (kTableSize - 1) + 0.5f) : 0;  // NaN → 0
      rgba_[4 * i + c] = table_[idx];
    }
    rgba_[4 * i + 3] = 255;
  }
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (width_ != width || height_ != height) {
    width_ = width;
    height_ = height;
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width_, height_, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
  }
}

void write_window_pixels(const std::string& path, int w, int h) {
  std::vector<unsigned char> px(static_cast<size_t>(w) * h * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, px.data());
  // GL's rows run bottom to top, write_image's top to bottom; it takes linear RGB.
  std::vector<float> rgb(px.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w * 3; ++x)
      rgb[static_cast<size_t>(y) * w * 3 + x] = srgb_to_linear(px[static_cast<size_t>(h - 1 - y) * w * 3 + x] / 255.0f);
  write_image(path, w, h, rgb);
}

}  // namespace zrak::demo
