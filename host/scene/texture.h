// Textures: loaded with OpenImageIO into linear float, sampled bilinearly with wrap modes in
// code (no OpenCL images: docs/architecture.md, "Device records"). sample_bilinear is the host
// reference of the kernel's filter (kernels/lib/texture.cl, with the renderer).
#pragma once

#include <string>
#include <vector>

#include "host/scene/scene.h"

namespace zrak {

// PNG, JPEG, TGA, PPM, EXR, HDR, … as 1 (greyscale) or 3 (RGB) channels; 8-bit sRGB files
// are decoded to linear, float files kept as they are. A grey file asked for as RGB repeats
// its channel; an RGB file asked for as grey becomes its mean. InputError naming the file.
// With `data`, integer files are read as stored (k / 255), not sRGB-decoded: maps of numbers
// such as normal maps (Texture::data).
Texture load_texture(const std::string& path, int channels, TextureWrap wrap = TextureWrap::kRepeat,
                     bool data = false);

// A texture from linear RGB texels (rows top to bottom, 3 floats each), reduced to `channels`
// as load_texture does; `path` labels it (errors; textures that are no file, such as a
// model's embedded image, use "MODEL:*N"). InputError when a texel is not finite.
Texture make_texture(const std::string& path, int width, int height, const std::vector<float>& rgb,
                     int channels, TextureWrap wrap = TextureWrap::kRepeat);

// Index of `path` (loaded with `channels`) in scene.textures, loading it on first use.
int add_texture(Scene& scene, const std::string& path, int channels, TextureWrap wrap = TextureWrap::kRepeat,
                bool data = false);

// Bilinear filtering at (u, v), v = 0 at the bottom row (OBJ/glTF convention), texel centres
// at (i + 0.5) / width. Returns RGB (a greyscale texture's value in all three).
Vec3 sample_bilinear(const Texture& texture, const Vec2& uv);

}  // namespace zrak
