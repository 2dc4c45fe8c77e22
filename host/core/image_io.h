// Image files: PNG through libpng and PFM (float) by zrak's own code; everything else through
// OpenImageIO, loaded on first use as libzrak_oiio.so (host/core/oiio_module.cpp says why).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace zrak {

// Writes linear float RGB (3 floats per pixel, rows top to bottom): 8-bit sRGB for PNG/JPEG/
// TGA/PPM, float for EXR/HDR/PFM. Written under a temporary name beside `path` and renamed, so an
// existing file is replaced only by a complete new image. Throws zrak::Error naming the file.
void write_image(const std::string& path, int width, int height, const std::vector<float>& rgb);

// Reads any image OpenImageIO reads as float RGB (sRGB files are decoded to linear); PNG and
// PFM without loading it.
// Throws zrak::InputError naming the file.
std::vector<float> read_image(const std::string& path, int& width, int& height);

// How read_image_as decodes: `srgb` false keeps integer files' values as stored (k / 255 for
// 8-bit: data such as normal or metallic-roughness maps, which are not colours); `alpha`
// adds a fourth value per pixel, the file's alpha as stored (never decoded; 1 when the file
// has none).
struct ImageRead {
  bool srgb = true;
  bool alpha = false;
};
std::vector<float> read_image_as(const std::string& path, int& width, int& height, ImageRead how);

// The same for an encoded image held in memory (a PNG or JPEG embedded in a model file):
// `name` labels its errors, `format_hint` is its extension when known ("png", "jpg").
std::vector<float> read_image_from_memory(const std::string& name, const void* data, size_t size,
                                          const std::string& format_hint, int& width, int& height);
std::vector<float> read_image_from_memory_as(const std::string& name, const void* data, size_t size,
                                             const std::string& format_hint, int& width, int& height,
                                             ImageRead how);

// Text drawn into linear-or-display float RGB pixels in place (charts), by OpenImageIO.
struct TextLabel {
  int x = 0, y = 0, size = 13;  // baseline origin and height in pixels
  std::string text;
  float colour[3] = {1.0f, 1.0f, 1.0f};
};
// False (with OpenImageIO's reason in *why) when the font is missing.
bool render_text(std::vector<float>& rgb, int width, int height, const std::vector<TextLabel>& labels,
                 const std::string& font, std::string* why = nullptr);

// The exact piecewise sRGB curve (IEC 61966-2-1) that write_image and read_image use, for
// callers that encode or decode pixels themselves (the demos' window texture and screenshots).
// Linear → 8-bit sRGB: clamped to 0 … 1 (NaN → 0), rounded to the nearest step.
uint8_t encode_srgb8(float linear);
// An sRGB-encoded value in 0 … 1 → linear.
float srgb_to_linear(float srgb);

}  // namespace zrak
