// The C interface of libzrak_oiio.so (host/core/oiio_module.cpp), which host/core/image_io.cpp
// loads on first use. Every function returns 1 on success, or 0 with a message in `error`.
#pragma once

#include <cstddef>

extern "C" {

// The largest image the readers accept, checked against the file's header before any pixel
// is allocated: sides up to 65536 and at most 2^28 channel values (1 GiB as floats).
enum { kZrakOiioMaxSide = 65536 };
static const size_t kZrakOiioMaxValues = size_t(1) << 28;

struct ZrakOiioImage {
  float* pixels;    // width × height × channels floats, freed with zrak_oiio_free
  int width, height, channels;
  int is_float;     // the file stores floating-point pixels (EXR, HDR)
  int is_linear;    // the file says its integer pixels are linear, not sRGB
};

struct ZrakOiioText {
  int x, y, size;   // baseline origin and height in pixels
  const char* text;
  float colour[3];  // display values 0 … 1
};

// 3-channel pixels: float (is_float) or 8-bit, written by the format the extension names.
int zrak_oiio_write(const char* path, int width, int height, int is_float, const void* pixels, char* error,
                    size_t error_size);
int zrak_oiio_read(const char* path, ZrakOiioImage* out, char* error, size_t error_size);
int zrak_oiio_read_memory(const void* data, size_t size, const char* format_hint, ZrakOiioImage* out, char* error,
                          size_t error_size);
void zrak_oiio_free(float* pixels);
// Draws `count` labels into 3-channel float pixels in place, in the named font.
int zrak_oiio_render_text(float* rgb, int width, int height, const ZrakOiioText* texts, int count, const char* font,
                          char* error, size_t error_size);

}  // extern "C"
