// Evaluating a material parameter at a hit's texture coordinates: the host reference of
// kernels/lib/material.cl (zk_material_rgb / zk_material_scalar), operation for operation.
#pragma once

#include <vector>

#include "host/scene/scene.h"

namespace zrak {

// constant × texture(R(uv_rotation) · (uv · uv_scale) + uv_offset), or the constant alone;
// R(θ) = [cos θ  sin θ; -sin θ  cos θ] (u' = u·cos θ + v·sin θ), the identity when θ = 0.
Vec3 evaluate_rgb(const MaterialParam& p, const std::vector<Texture>& textures, const Vec2& uv);

// constant.x × (the texture's value; an RGB texture's mean), or constant.x alone.
float evaluate_scalar(const MaterialParam& p, const std::vector<Texture>& textures, const Vec2& uv);

}  // namespace zrak
