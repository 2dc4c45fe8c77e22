#include "host/core/image_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "host/core/check.h"
#include "host/core/file_io.h"

namespace zrak {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Formats that hold linear float; everything else gets display-ready 8-bit sRGB.
bool is_float_format(const std::string& ext) { return ext == ".exr" || ext == ".hdr"; }

// The exact piecewise sRGB curve (IEC 61966-2-1), not a 2.2 power: an 8-bit round trip must
// return the value written to within one step.
float linear_to_srgb(float c) {
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// OIIO keeps its message per object, with a global fallback for failures before one exists.
std::string oiio_error(const std::string& own) {
  const std::string global = OIIO::geterror();
  if (!own.empty()) return own;
  return global.empty() ? "unknown OpenImageIO error" : global;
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
  const fs::path target(path);
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(path + ": cannot write: directory " + dir.string() + " does not exist");

  // temporary_path_for keeps the extension last, so OIIO picks the writer from it.
  const std::string ext = lower(target.extension().string());
  const std::string tmp = temporary_path_for(path);

  auto out = OIIO::ImageOutput::create(tmp);
  if (!out) {
    OIIO::geterror();  // its message names the temporary file; ours names the user's
    throw Error(path + ": cannot write: no image format for the extension '" + ext + "'");
  }

  const bool as_float = is_float_format(ext);
  OIIO::ImageSpec spec(width, height, 3, as_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", as_float ? "Linear" : "sRGB");

  std::vector<uint8_t> srgb;
  const void* pixels = rgb.data();
  if (!as_float) {
    srgb.resize(rgb.size());
    std::transform(rgb.begin(), rgb.end(), srgb.begin(), encode_srgb8);
    pixels = srgb.data();
  }

  const bool ok = out->open(tmp, spec) && out->write_image(spec.format, pixels) && out->close();
  if (!ok) {
    const std::string why = oiio_error(out->geterror());
    out.reset();  // closes the file before it is removed
    std::remove(tmp.c_str());
    throw Error(path + ": cannot write image: " + why);
  }
  out.reset();
  commit_temporary(tmp, path);
}

namespace {

// The pixels of an opened image as linear float RGB; `label` names it in errors.
std::vector<float> read_rgb(OIIO::ImageInput& in, const std::string& label, int& width,
                            int& height) {
  const OIIO::ImageSpec& spec = in.spec();
  const int nc = spec.nchannels;
  if (spec.width <= 0 || spec.height <= 0 || nc <= 0)
    throw InputError(label, "image has no pixels");

  std::vector<float> all(size_t(spec.width) * size_t(spec.height) * size_t(nc));
  if (!in.read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, all.data()))
    throw InputError(label, "cannot read image: " + oiio_error(in.geterror()));

  // Integer pixels (8/16-bit PNG, JPEG, …) are sRGB-encoded unless the file says it is linear;
  // float formats (EXR, HDR) are linear already.
  const std::string colorspace = lower(spec.get_string_attribute("oiio:ColorSpace"));
  const bool decode = !spec.format.is_floating_point() && colorspace != "linear";

  // Grey (with or without alpha) becomes R = G = B; alpha and extra channels are dropped.
  const size_t n = size_t(spec.width) * size_t(spec.height);
  std::vector<float> rgb(n * 3);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const float v = all[i * nc + (nc >= 3 ? c : 0)];
      rgb[i * 3 + c] = decode ? srgb_to_linear(v) : v;
    }
  width = spec.width;
  height = spec.height;
  return rgb;
}

}  // namespace

std::vector<float> read_image(const std::string& path, int& width, int& height) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "cannot open image: no such file");

  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path, "cannot open image: " + oiio_error(""));
  return read_rgb(*in, path, width, height);
}

std::vector<float> read_image_from_memory(const std::string& name, const void* data, size_t size,
                                          const std::string& format_hint, int& width, int& height) {
  // OIIO picks the reader by the name's extension (and tries the others when that one fails).
  OIIO::Filesystem::IOMemReader memory(const_cast<void*>(data), size);
  const std::string as_file =
      "embedded." + (format_hint.empty() ? std::string("png") : lower(format_hint));
  auto in = OIIO::ImageInput::open(as_file, nullptr, &memory);
  if (!in) throw InputError(name, "cannot decode embedded image: " + oiio_error(""));
  return read_rgb(*in, name, width, height);
}

}  // namespace zrak
