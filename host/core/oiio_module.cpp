// The OpenImageIO side of host/core/image_io.cpp, built as a module of its own
// (libzrak_oiio.so) that image_io.cpp loads the first time it needs it.
//
// Why a module: Debian's libOpenImageIO embeds every format plugin and so links 260 shared
// libraries (OpenCV, FFmpeg, GDAL, OpenVDB, …). Linked into zrak they made every process
// spend 0.4 s in the dynamic loader before main, and made the OpenCL driver's own dlopen
// (PoCL and LLVM, searched through that global scope) another 0.4 s slower. Loaded here,
// privately (RTLD_LOCAL), only a run that reads or writes an image format other than PNG
// pays for it.
//
// A plain C interface, so that nothing of OIIO's C++ types crosses the boundary: every
// function returns 1 on success, or 0 with a message in `error` (`error_size` bytes).
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include "host/core/oiio_module.h"

namespace {

int fail(const std::string& message, char* error, size_t error_size) {
  if (error_size > 0) {
    std::strncpy(error, message.c_str(), error_size - 1);
    error[error_size - 1] = '\0';
  }
  return 0;
}

// OIIO keeps its message per object, with a global fallback for failures before one exists.
std::string oiio_error(const std::string& own) {
  const std::string global = OIIO::geterror();
  if (!own.empty()) return own;
  return global.empty() ? "unknown OpenImageIO error" : global;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Reads every channel of an opened image as float into a malloc'd array the caller frees
// with zrak_oiio_free.
int read_opened(OIIO::ImageInput& in, ZrakOiioImage* out, char* error, size_t error_size) {
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) return fail("image has no pixels", error, error_size);
  // The size comes from the file's header, before any pixel: a 24 KB PNG may claim
  // 100000². Refuse what zrak would not keep rather than allocate for it first.
  const size_t n = size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels);
  if (spec.width > kZrakOiioMaxSide || spec.height > kZrakOiioMaxSide || spec.nchannels > 64 ||
      n > kZrakOiioMaxValues)
    return fail("the image claims " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " pixels of " +
                    std::to_string(spec.nchannels) + " channels: more than zrak reads (sides up to " +
                    std::to_string(kZrakOiioMaxSide) + ", at most " + std::to_string(kZrakOiioMaxValues) +
                    " channel values, e.g. 8192x8192 RGBA)",
                error, error_size);
  float* pixels = static_cast<float*>(std::malloc(n * sizeof(float)));
  if (!pixels) return fail("out of memory for the image's pixels", error, error_size);
  if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels)) {
    std::free(pixels);
    return fail("cannot read image: " + oiio_error(in.geterror()), error, error_size);
  }
  out->pixels = pixels;
  out->width = spec.width;
  out->height = spec.height;
  out->channels = spec.nchannels;
  out->is_float = spec.format.is_floating_point() ? 1 : 0;
  out->is_linear = lower(spec.get_string_attribute("oiio:ColorSpace")) == "linear" ? 1 : 0;
  return 1;
}

}  // namespace

extern "C" {

int zrak_oiio_write(const char* path, int width, int height, int is_float, const void* pixels, char* error,
                    size_t error_size) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) {
    OIIO::geterror();  // its message names the temporary file; the caller names the user's
    return fail("no image format for this extension", error, error_size);
  }
  OIIO::ImageSpec spec(width, height, 3, is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", is_float ? "Linear" : "sRGB");
  const bool ok = out->open(path, spec) && out->write_image(spec.format, pixels) && out->close();
  if (!ok) return fail(oiio_error(out->geterror()), error, error_size);
  return 1;
}

int zrak_oiio_read(const char* path, ZrakOiioImage* out, char* error, size_t error_size) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return fail("cannot open image: " + oiio_error(""), error, error_size);
  return read_opened(*in, out, error, error_size);
}

int zrak_oiio_read_memory(const void* data, size_t size, const char* format_hint, ZrakOiioImage* out, char* error,
                          size_t error_size) {
  // OIIO picks the reader by the name's extension (and tries the others when that one fails).
  OIIO::Filesystem::IOMemReader memory(const_cast<void*>(data), size);
  const std::string as_file = "embedded." + (format_hint[0] ? lower(format_hint) : std::string("png"));
  auto in = OIIO::ImageInput::open(as_file, nullptr, &memory);
  if (!in) return fail("cannot decode embedded image: " + oiio_error(""), error, error_size);
  return read_opened(*in, out, error, error_size);
}

void zrak_oiio_free(float* pixels) { std::free(pixels); }

int zrak_oiio_render_text(float* rgb, int width, int height, const ZrakOiioText* texts, int count, const char* font,
                          char* error, size_t error_size) {
  const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf wrapped(spec, rgb), buffer;
  buffer.copy(wrapped);  // text drawn into a buffer of OIIO's own, then copied back
  for (int i = 0; i < count; ++i)
    if (!OIIO::ImageBufAlgo::render_text(buffer, texts[i].x, texts[i].y, texts[i].text, texts[i].size, font,
                                         texts[i].colour))
      return fail(oiio_error(buffer.geterror()), error, error_size);
  buffer.get_pixels(OIIO::ROI(0, width, 0, height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, rgb);
  return 1;
}

}  // extern "C"
