#include "host/core/image_io.h"

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <type_traits>

#include <dlfcn.h>
#include <png.h>
#include <unistd.h>

#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/oiio_module.h"

namespace zrak {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Formats that hold linear float; everything else gets display-ready 8-bit sRGB.
bool is_float_format(const std::string& ext) { return ext == ".exr" || ext == ".hdr" || ext == ".pfm"; }

// The exact piecewise sRGB curve (IEC 61966-2-1), not a 2.2 power: an 8-bit round trip must
// return the value written to within one step.
float linear_to_srgb(float c) {
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// --- OpenImageIO, loaded on first use (host/core/oiio_module.cpp says why) ---------------

struct OiioModule {
  decltype(&zrak_oiio_write) write = nullptr;
  decltype(&zrak_oiio_read) read = nullptr;
  decltype(&zrak_oiio_read_memory) read_memory = nullptr;
  decltype(&zrak_oiio_free) free = nullptr;
  decltype(&zrak_oiio_render_text) render_text = nullptr;
};

// Where libzrak_oiio.so is: $ZRAK_OIIO_MODULE, else where the build put it, else beside the
// executable.
std::vector<std::string> module_candidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("ZRAK_OIIO_MODULE"); env && *env) paths.push_back(env);
  paths.push_back(ZRAK_OIIO_MODULE_PATH);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) paths.push_back((exe.parent_path() / fs::path(ZRAK_OIIO_MODULE_PATH).filename()).string());
  return paths;
}

const OiioModule& oiio() {
  static OiioModule module;
  static std::string failure;
  static std::once_flag once;
  std::call_once(once, [] {
    void* handle = nullptr;
    std::string tried;
    for (const std::string& path : module_candidates()) {
      handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle) break;
      tried += "\n  " + std::string(dlerror());
    }
    if (!handle) {
      failure = "image formats other than PNG, PFM and binary PPM/PGM need zrak's OpenImageIO module, which did "
                "not load:" +
                tried + "\n  (rebuild zrak, or set ZRAK_OIIO_MODULE to libzrak_oiio.so)";
      return;
    }
    auto get = [&](auto& fn, const char* name) {
      fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(handle, name));
      if (!fn && failure.empty()) failure = std::string("the OpenImageIO module lacks ") + name;
    };
    get(module.write, "zrak_oiio_write");
    get(module.read, "zrak_oiio_read");
    get(module.read_memory, "zrak_oiio_read_memory");
    get(module.free, "zrak_oiio_free");
    get(module.render_text, "zrak_oiio_render_text");
  });
  if (!failure.empty()) throw Error(failure);
  return module;
}

constexpr size_t kMessageSize = 1024;

// PNG, the format renders are written in most, through libpng itself: no OpenImageIO to load.
// 8-bit RGB with an sRGB chunk, as OpenImageIO writes it. Returns libpng's message or "".
std::string write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& srgb) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  if (png_image_write_to_file(&image, path.c_str(), 0, srgb.data(), 0, nullptr)) return "";
  const std::string why = image.message[0] ? image.message : "libpng failed";
  png_image_free(&image);
  return why;
}

// RGB (3 values a pixel) as RGBA with alpha 1.
std::vector<float> with_opaque_alpha(const std::vector<float>& rgb) {
  std::vector<float> rgba(rgb.size() / 3 * 4);
  for (size_t i = 0; i < rgb.size() / 3; ++i) {
    for (size_t c = 0; c < 3; ++c) rgba[4 * i + c] = rgb[3 * i + c];
    rgba[4 * i + 3] = 1.0f;
  }
  return rgba;
}

bool is_png(const void* data, size_t size) {
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return size >= 8 && std::memcmp(data, signature, 8) == 0;
}

// PNG read through libpng's simplified API too: its errors come back as text (OpenImageIO's
// PNG reader lets libpng print them, a second line beside zrak's), and the size is checked
// from the header before any pixel is allocated. 8-bit files are sRGB-encoded; 16-bit ones
// come as libpng's linear values; grey becomes R = G = B; alpha is dropped (not multiplied in),
// or with ImageRead::alpha kept as a fourth value; with ImageRead::srgb false 8-bit values stay k / 255.
std::vector<float> read_png(const std::string& name, const std::vector<char>& bytes, int& width, int& height,
                            ImageRead how = {}) {
  if (!is_png(bytes.data(), bytes.size())) throw InputError(name, "cannot read image: not a PNG file (no PNG signature)");
  // Every chunk's length must lie within the file before libpng sees it: libpng allocates
  // what a length field says (a 154-byte file once took 1.9 GB before its error).
  for (size_t at = 8;;) {
    if (at + 12 > bytes.size())
      throw InputError(name, "cannot read image: the PNG ends inside a chunk header at byte " + std::to_string(at));
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + at;
    const size_t length = size_t(p[0]) << 24 | size_t(p[1]) << 16 | size_t(p[2]) << 8 | size_t(p[3]);
    if (length > bytes.size() - at - 12)
      throw InputError(name, "cannot read image: PNG chunk " +
                                 quote_excerpt(std::string(reinterpret_cast<const char*>(p + 4), 4)) + " at byte " +
                                 std::to_string(at) + " claims " + std::to_string(length) +
                                 " bytes, more than the file has after it");
    if (std::memcmp(p + 4, "IEND", 4) == 0) break;
    at += 12 + length;
  }
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  const auto failed = [&](const std::string& what) {
    const std::string why = image.message[0] ? std::string(image.message) : std::string("libpng failed");
    png_image_free(&image);
    return InputError(name, what + why);
  };
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) throw failed("cannot read image: ");
  const bool sixteen = (image.format & PNG_FORMAT_FLAG_LINEAR) != 0;
  const size_t w = image.width, h = image.height;
  if (w > size_t(kZrakOiioMaxSide) || h > size_t(kZrakOiioMaxSide) || w * h * 4 > kZrakOiioMaxValues) {
    png_image_free(&image);
    throw InputError(name, "the image claims " + std::to_string(w) + "x" + std::to_string(h) +
                               " pixels: more than zrak reads (sides up to " + std::to_string(kZrakOiioMaxSide) +
                               ", at most " + std::to_string(kZrakOiioMaxValues) + " channel values, e.g. 8192x8192 RGBA)");
  }
  image.format = sixteen ? PNG_FORMAT_LINEAR_RGB_ALPHA : PNG_FORMAT_RGBA;
  const size_t nc = how.alpha ? 4 : 3;
  std::vector<float> rgb(w * h * nc);
  if (sixteen) {
    std::vector<uint16_t> px(w * h * 4);
    if (!png_image_finish_read(&image, nullptr, px.data(), 0, nullptr)) throw failed("cannot read image: ");
    for (size_t i = 0; i < w * h; ++i)
      for (size_t c = 0; c < nc; ++c) rgb[i * nc + c] = px[i * 4 + c] / 65535.0f;
  } else {
    // libpng's simplified API premultiplies nothing for 8-bit RGBA: the values are as stored.
    std::vector<uint8_t> px(w * h * 4);
    if (!png_image_finish_read(&image, nullptr, px.data(), 0, nullptr)) throw failed("cannot read image: ");
    float table[256];  // the same floats as srgb_to_linear per value, without a pow each
    for (int k = 0; k < 256; ++k)
      table[k] = how.srgb ? srgb_to_linear(static_cast<float>(k) / 255.0f) : static_cast<float>(k) / 255.0f;
    for (size_t i = 0; i < w * h; ++i)
      for (size_t c = 0; c < nc; ++c)
        rgb[i * nc + c] = c == 3 ? static_cast<float>(px[i * 4 + 3]) / 255.0f : table[px[i * 4 + c]];
  }
  png_image_free(&image);
  width = static_cast<int>(w);
  height = static_cast<int>(h);
  return rgb;
}

// PFM (Portable Float Map) in zrak's own code, so that an exact float image needs no
// OpenImageIO: the GPU check (tools/gpu-check.sh) compares a GPU's render with PoCL's on a
// machine that has none of zrak's packages. A header of three text lines — "PF" (RGB) or
// "Pf" (grey), "W H", the scale, whose sign gives the byte order (negative: little-endian) —
// then W × H pixels of 32-bit floats, rows bottom to top.
bool host_is_little_endian() {
  const uint32_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

void write_pfm(const std::string& path, int width, int height, const std::vector<float>& rgb) {
  std::string bytes = "PF\n" + std::to_string(width) + " " + std::to_string(height) + "\n" +
                      (host_is_little_endian() ? "-1.0\n" : "1.0\n");
  const size_t header = bytes.size(), row = size_t(width) * 3;
  bytes.resize(header + rgb.size() * sizeof(float));
  for (int y = 0; y < height; ++y)
    std::memcpy(&bytes[header + size_t(height - 1 - y) * row * sizeof(float)], &rgb[size_t(y) * row],
                row * sizeof(float));
  write_file_atomic(path, bytes.data(), bytes.size());
}

std::vector<float> read_pfm(const std::string& name, const std::vector<char>& bytes, int& width, int& height,
                            ImageRead how = {}) {
  const auto bad = [&](const std::string& why) { return InputError(name, "cannot read image: " + why); };
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != 'F' && bytes[1] != 'f'))
    throw bad("not a PFM file (it does not start with PF or Pf)");
  const int channels = bytes[1] == 'F' ? 3 : 1;
  // The three header fields, each after white space; the pixels start one byte after the last.
  size_t at = 2;
  const auto field = [&](const char* what) {
    while (at < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[at]))) ++at;
    const size_t start = at;
    while (at < bytes.size() && at - start < 32 && !std::isspace(static_cast<unsigned char>(bytes[at]))) ++at;
    if (start == at || at == bytes.size()) throw bad(std::string("the PFM header ends before its ") + what);
    return std::string(bytes.data() + start, at - start);
  };
  const std::string w_text = field("width"), h_text = field("height"), scale_text = field("scale");
  ++at;  // the one white-space byte that ends the header
  char* end = nullptr;
  const long w = std::strtol(w_text.c_str(), &end, 10);
  if (*end != '\0' || w < 1) throw bad("PFM width " + quote_excerpt(w_text) + " is not a positive whole number");
  const long h = std::strtol(h_text.c_str(), &end, 10);
  if (*end != '\0' || h < 1) throw bad("PFM height " + quote_excerpt(h_text) + " is not a positive whole number");
  const double scale = std::strtod(scale_text.c_str(), &end);
  if (*end != '\0' || !std::isfinite(scale) || scale == 0.0)
    throw bad("PFM scale " + quote_excerpt(scale_text) + " is not a non-zero number");
  if (w > long(kZrakOiioMaxSide) || h > long(kZrakOiioMaxSide) || size_t(w) * size_t(h) * 4 > kZrakOiioMaxValues)
    throw InputError(name, "the image claims " + std::to_string(w) + "x" + std::to_string(h) +
                               " pixels: more than zrak reads (sides up to " + std::to_string(kZrakOiioMaxSide) +
                               ", at most " + std::to_string(kZrakOiioMaxValues) + " channel values)");
  const size_t values = size_t(w) * size_t(h) * size_t(channels);
  if (bytes.size() - std::min(at, bytes.size()) != values * sizeof(float))
    throw bad("a " + std::to_string(w) + "x" + std::to_string(h) + " PFM has " + std::to_string(values * sizeof(float)) +
              " bytes of pixels, this one " + std::to_string(bytes.size() - std::min(at, bytes.size())));
  const bool swap = (scale < 0.0) != host_is_little_endian();
  std::vector<float> rgb(size_t(w) * size_t(h) * 3);
  for (size_t y = 0; y < size_t(h); ++y)
    for (size_t x = 0; x < size_t(w); ++x)
      for (int c = 0; c < 3; ++c) {
        // Rows bottom to top in the file, top to bottom in memory.
        const size_t i = ((size_t(h) - 1 - y) * size_t(w) + x) * size_t(channels) + size_t(channels == 3 ? c : 0);
        unsigned char b[4];
        std::memcpy(b, bytes.data() + at + i * sizeof(float), 4);
        if (swap) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
        std::memcpy(&rgb[(y * size_t(w) + x) * 3 + size_t(c)], b, 4);
      }
  width = int(w);
  height = int(h);
  return how.alpha ? with_opaque_alpha(rgb) : rgb;
}

// Binary PGM and PPM (P5, P6) in zrak's own code too: BART's scenes have 60 PPM textures, and
// the GPU check runs them without OpenImageIO. A header of "P5" or "P6", width, height and
// the largest value (1 … 65535), separated by white space and '#' comments, one white-space
// byte, then the samples (two bytes each, big-endian, when the largest value is above 255).
// Samples are sRGB-encoded (OpenImageIO names PNM "Rec709", not linear): value × (1 / largest),
// then the sRGB curve, which for 8-bit files gives OpenImageIO's values bit for bit (tested on
// BART's 60). Grey becomes R = G = B.
std::vector<float> read_pnm(const std::string& name, const std::vector<char>& bytes, int& width, int& height,
                            ImageRead how = {}) {
  const auto bad = [&](const std::string& why) { return InputError(name, "cannot read image: " + why); };
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '6'))
    throw bad("not a binary PGM or PPM file (it does not start with P5 or P6)");
  const int channels = bytes[1] == '6' ? 3 : 1;
  size_t at = 2;
  const auto field = [&](const char* what) {
    for (;;) {
      while (at < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[at]))) ++at;
      if (at < bytes.size() && bytes[at] == '#') {
        while (at < bytes.size() && bytes[at] != '\n' && bytes[at] != '\r') ++at;
        continue;
      }
      break;
    }
    unsigned long value = 0;
    const size_t start = at;
    while (at < bytes.size() && bytes[at] >= '0' && bytes[at] <= '9' && at - start < 9)
      value = value * 10 + static_cast<unsigned long>(bytes[at++] - '0');
    if (start == at || at == bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[at])))
      throw bad(std::string("the header's ") + what + " is not a whole number followed by white space");
    return value;
  };
  const unsigned long w = field("width"), h = field("height"), largest = field("largest value");
  ++at;  // the one white-space byte that ends the header
  if (w < 1 || h < 1) throw bad("an image of " + std::to_string(w) + "x" + std::to_string(h) + " pixels");
  if (largest < 1 || largest > 65535) throw bad("largest value " + std::to_string(largest) + " is not in 1 … 65535");
  if (w > size_t(kZrakOiioMaxSide) || h > size_t(kZrakOiioMaxSide) || size_t(w) * size_t(h) * 4 > kZrakOiioMaxValues)
    throw InputError(name, "the image claims " + std::to_string(w) + "x" + std::to_string(h) +
                               " pixels: more than zrak reads (sides up to " + std::to_string(kZrakOiioMaxSide) +
                               ", at most " + std::to_string(kZrakOiioMaxValues) + " channel values)");
  const size_t sample_bytes = largest > 255 ? 2 : 1;
  const size_t samples = size_t(w) * size_t(h) * size_t(channels);
  if (bytes.size() - at < samples * sample_bytes)
    throw bad("a " + std::to_string(w) + "x" + std::to_string(h) + " image needs " +
              std::to_string(samples * sample_bytes) + " bytes of samples, this one has " +
              std::to_string(bytes.size() - at));
  // One decoded value per possible sample: the curve is evaluated 256 (or 65536) times, not
  // once per sample. × (1 / largest) rather than / largest, as OpenImageIO converts: the last
  // bits the textures had before.
  std::vector<float> decoded(largest + 1);
  const float scale = 1.0f / float(largest);
  for (size_t v = 0; v <= largest; ++v) decoded[v] = how.srgb ? srgb_to_linear(float(v) * scale) : float(v) * scale;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + at;
  std::vector<float> rgb(size_t(w) * size_t(h) * 3);
  for (size_t i = 0; i < size_t(w) * size_t(h); ++i)
    for (int c = 0; c < 3; ++c) {
      const size_t k = i * size_t(channels) + size_t(channels == 3 ? c : 0);
      const size_t v = sample_bytes == 2 ? size_t(p[2 * k]) << 8 | p[2 * k + 1] : p[k];
      if (v > largest)
        throw bad("sample " + std::to_string(k) + " is " + std::to_string(v) + ", above the largest value " +
                  std::to_string(largest));
      rgb[i * 3 + size_t(c)] = decoded[v];
    }
  width = int(w);
  height = int(h);
  return how.alpha ? with_opaque_alpha(rgb) : rgb;
}

}  // namespace

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

uint8_t encode_srgb8(float linear) {
  // NaN compares false, so it lands on 0 instead of reaching lround (undefined there).
  const float c = linear > 0.0f ? std::min(linear, 1.0f) : 0.0f;
  return static_cast<uint8_t>(std::lround(255.0f * linear_to_srgb(c)));
}

void write_image(const std::string& path, int width, int height, const std::vector<float>& rgb) {
  if (width <= 0 || height <= 0)
    throw Error(path + ": cannot write a " + std::to_string(width) + "x" + std::to_string(height) +
                " image");
  if (rgb.size() != size_t(width) * size_t(height) * 3)
    throw Error(path + ": " + std::to_string(rgb.size()) + " floats for a " + std::to_string(width) +
                "x" + std::to_string(height) + " RGB image");

  // OIIO's own message for a missing directory is vague ("Could not open file"); say which.
  const fs::path target(output_target(path));
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(path + ": cannot write: directory " + dir.string() + " does not exist");

  // A device or FIFO without an extension (-o /dev/stdout) gets a PNG.
  std::string ext = lower(target.extension().string());
  if (ext.empty() && fs::exists(target, ec) && !fs::is_regular_file(target, ec)) ext = ".png";
  const bool as_float = is_float_format(ext);
  std::vector<uint8_t> srgb;
  if (!as_float) {
    srgb.resize(rgb.size());
    std::transform(rgb.begin(), rgb.end(), srgb.begin(), encode_srgb8);
  }
  if (ext == ".pfm") return write_pfm(path, width, height, rgb);
  // The temporary keeps the extension last, so OIIO picks the writer from it.
  write_output(path, [&](const std::string& tmp) {
    std::string why;
    if (ext == ".png") {
      why = write_png(tmp, width, height, srgb);
    } else {
      const OiioModule& m = oiio();
      char message[kMessageSize] = "";
      if (!m.write(tmp.c_str(), width, height, as_float ? 1 : 0,
                   as_float ? static_cast<const void*>(rgb.data()) : static_cast<const void*>(srgb.data()), message,
                   sizeof message)) {
        why = message;
        if (why == "no image format for this extension")
          throw Error(path + ": cannot write: no image format for the extension '" + ext + "'");
      }
    }
    if (!why.empty()) throw Error(path + ": cannot write image: " + why);
  });
}

bool render_text(std::vector<float>& rgb, int width, int height, const std::vector<TextLabel>& labels,
                 const std::string& font, std::string* why) {
  ZK_ASSERT(rgb.size() == size_t(width) * size_t(height) * 3, "render_text: pixels for another size");
  std::vector<ZrakOiioText> texts;
  for (const TextLabel& l : labels)
    texts.push_back({l.x, l.y, l.size, l.text.c_str(), {l.colour[0], l.colour[1], l.colour[2]}});
  char message[kMessageSize] = "";
  if (oiio().render_text(rgb.data(), width, height, texts.data(), static_cast<int>(texts.size()), font.c_str(),
                         message, sizeof message))
    return true;
  if (why) *why = message;
  return false;
}

namespace {

// An image the module read (any channels, float) as linear float RGB; `label` names it in
// errors. The module's pixels are freed however this ends.
std::vector<float> to_linear_rgb(const ZrakOiioImage& image, int& width, int& height, ImageRead how = {}) {
  const OiioModule& m = oiio();
  std::unique_ptr<float, decltype(m.free)> owned(image.pixels, m.free);
  const int nc = image.channels;
  // Integer pixels (8/16-bit PNG, JPEG, …) are sRGB-encoded unless the file says it is linear;
  // float formats (EXR, HDR) are linear already.
  const bool decode = how.srgb && !image.is_float && !image.is_linear;
  // 8-bit values (k / 255, as the module hands them over) decode through a table: the same
  // floats as srgb_to_linear, without a pow per value (a 33 380 × 1000 JPEG took 14 s).
  static const std::vector<float> table = [] {
    std::vector<float> t(256);
    for (int k = 0; k < 256; ++k) t[k] = srgb_to_linear(static_cast<float>(k) / 255.0f);
    return t;
  }();
  const auto linear = [&](float v) {
    const float k = std::nearbyint(v * 255.0f);
    if (k >= 0.0f && k <= 255.0f && static_cast<float>(k) / 255.0f == v) return table[static_cast<int>(k)];
    return srgb_to_linear(v);
  };
  // Grey (with or without alpha) becomes R = G = B; alpha and extra channels are dropped.
  // With how.alpha, a fourth value: the file's alpha (grey + alpha: its second channel; RGBA:
  // its fourth), never decoded, or 1 when it has none.
  const size_t n = size_t(image.width) * size_t(image.height);
  const int out = how.alpha ? 4 : 3;
  const int alpha_at = nc == 2 ? 1 : nc >= 4 ? 3 : -1;
  std::vector<float> rgb(n * size_t(out));
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const float v = image.pixels[i * nc + (nc >= 3 ? c : 0)];
      rgb[i * out + c] = decode ? linear(v) : v;
    }
    if (how.alpha) rgb[i * out + 3] = alpha_at < 0 ? 1.0f : image.pixels[i * nc + alpha_at];
  }
  width = image.width;
  height = image.height;
  return rgb;
}

}  // namespace

std::vector<float> read_image(const std::string& path, int& width, int& height) {
  return read_image_as(path, width, height, ImageRead{});
}

std::vector<float> read_image_as(const std::string& path, int& width, int& height, ImageRead how) {
  require_within_read_root(path);
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "cannot open image: no such file");
  const std::string ext = lower(fs::path(path).extension().string());
  if (ext == ".png") return read_png(path, read_file(path), width, height, how);
  if (ext == ".pfm") return read_pfm(path, read_file(path), width, height, how);
  if (ext == ".ppm" || ext == ".pgm") return read_pnm(path, read_file(path), width, height, how);
  ZrakOiioImage image{};
  char message[kMessageSize] = "";
  if (!oiio().read(path.c_str(), &image, message, sizeof message)) throw InputError(path, message);
  return to_linear_rgb(image, width, height, how);
}

std::vector<float> read_image_from_memory(const std::string& name, const void* data, size_t size,
                                          const std::string& format_hint, int& width, int& height) {
  return read_image_from_memory_as(name, data, size, format_hint, width, height, ImageRead{});
}

std::vector<float> read_image_from_memory_as(const std::string& name, const void* data, size_t size,
                                             const std::string& format_hint, int& width, int& height,
                                             ImageRead how) {
  if (is_png(data, size)) {
    const char* bytes = static_cast<const char*>(data);
    return read_png(name, std::vector<char>(bytes, bytes + size), width, height, how);
  }
  ZrakOiioImage image{};
  char message[kMessageSize] = "";
  if (!oiio().read_memory(data, size, format_hint.c_str(), &image, message, sizeof message))
    throw InputError(name, message);
  return to_linear_rgb(image, width, height, how);
}

}  // namespace zrak
