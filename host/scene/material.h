// Evaluating a material parameter at a hit's texture coordinates: the host reference of
// kernels/lib/material.cl (zk_material_rgb / zk_material_scalar), operation for operation.
#pragma once

#include <limits>
#include <vector>

#include "host/scene/scene.h"

namespace zrak {

// A level of detail that samples every texture's level 0 (bilinear, as when magnified).
inline constexpr float kTextureLevelZero = -std::numeric_limits<float>::infinity();

// constant × texture(R(uv_rotation) · (uv · uv_scale) + uv_offset), or the constant alone;
// R(θ) = [cos θ  sin θ; -sin θ  cos θ] (u' = u·cos θ + v·sin θ), the identity when θ = 0.
// `lod`: the hit's ray-cone level of detail before the texture's size (cone_lod in
// host/scene/texture.h), which the texture turns into its own (texture_lod) for trilinear
// filtering.
Vec3 evaluate_rgb(const MaterialParam& p, const std::vector<Texture>& textures, const Vec2& uv,
                  float lod = kTextureLevelZero);

// constant.x × (the texture's value; an RGB texture's mean), or constant.x alone.
float evaluate_scalar(const MaterialParam& p, const std::vector<Texture>& textures, const Vec2& uv,
                      float lod = kTextureLevelZero);

}  // namespace zrak
