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

// --- Mip-maps and texture level of detail (docs/architecture.md, "Texture level of detail") ---

// Levels a width × height texture's full chain has: each level halves both sizes, rounding
// down, never below 1, until 1×1 (1 + floor(log2(max(width, height)))).
int mip_level_count(int width, int height);

// Fills texture.mips with levels 1 … down to 1×1, each a box filter of the level above in
// linear float: an even size averages texel pairs (2×2 blocks: the mean of four); an odd
// size n = 2m + 1 gives m texels, each the polyphase box over three source texels with
// weights (m - i) / n, m / n, (i + 1) / n, so every source texel weighs m / n in all and each
// level's texel i covers exactly [i, i + 1) / m of the texture (its mean and alignment kept).
void build_mip_levels(Texture& texture);

// Bilinear filtering (as sample_bilinear) in mip level `level` (0: texels; k: mips[k - 1]).
Vec3 sample_level(const Texture& texture, int level, const Vec2& uv);

// Trilinear filtering at level of detail `lod`: lod <= 0 (or NaN, or no mips) is
// sample_bilinear itself, bit for bit; lod >= the last level samples the last level; in
// between, the two nearest levels k = floor(lod) and k + 1 blended by lod - k.
// The host reference of zk_sample_trilinear (kernels/lib/texture.cl).
Vec3 sample_trilinear(const Texture& texture, const Vec2& uv, float lod);

// A ray cone's level of detail at a triangle hit, before the texture's size (Akenine-Möller et
// al., "Texture Level of Detail Strategies for Real-Time Ray Tracing", Ray Tracing Gems 2019):
//   0.5 · log2(uv_area / world_area) + log2(|cone_width| / |cos_nd|)
// with uv_area = |(uv1 - uv0) × (uv2 - uv0)| and world_area = |(p1 - p0) × (p2 - p0)| (both
// twice the triangle's area), cone_width the cone's width at the hit and cos_nd the cosine
// between the geometric normal and the ray. -inf where the uvs are degenerate (level 0).
// The host reference of zk_cone_lod.
float cone_lod(const Vec2& uv0, const Vec2& uv1, const Vec2& uv2, float world_area, float cone_width, float cos_nd);

// The level of detail in one texture for a hit's cone_lod, with the material parameter's
// uv scale: cone_lod + 0.5 · log2(width · height · |scale_u · scale_v|) (the texel area).
// The host reference of zk_texture_lod.
float texture_lod(const Texture& texture, const Vec2& uv_scale, float cone_lod);

}  // namespace zrak
