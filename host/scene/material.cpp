#include "host/scene/material.h"

#include <cmath>

#include "host/core/check.h"
#include "host/scene/texture.h"

namespace zrak {
namespace {

Vec3 sample(const MaterialParam& p, const std::vector<Texture>& textures, const Vec2& uv, float lod) {
  ZK_ASSERT(p.texture < static_cast<int>(textures.size()), "material texture index in range");
  const Texture& t = textures[p.texture];
  if (p.uv_rotation == 0.0f) {
    const Vec2 st(uv.x * p.uv_scale.x + p.uv_offset.x, uv.y * p.uv_scale.y + p.uv_offset.y);
    return sample_trilinear(t, st, texture_lod(t, p.uv_scale, lod));
  }
  // R(θ) · (uv · scale) + offset, R = [c s; -s c] (KHR_texture_transform's sense); a rotation
  // keeps areas, so the level of detail is as without it.
  const float c = std::cos(p.uv_rotation), s = std::sin(p.uv_rotation);
  const float su = uv.x * p.uv_scale.x, sv = uv.y * p.uv_scale.y;
  const Vec2 st(c * su + s * sv + p.uv_offset.x, c * sv - s * su + p.uv_offset.y);
  return sample_trilinear(t, st, texture_lod(t, p.uv_scale, lod));
}

}  // namespace

Vec3 evaluate_rgb(const MaterialParam& p, const std::vector<Texture>& textures, const Vec2& uv, float lod) {
  if (p.texture < 0) return p.constant;
  const Vec3 t = sample(p, textures, uv, lod);
  return Vec3(p.constant.x * t.x, p.constant.y * t.y, p.constant.z * t.z);
}

float evaluate_scalar(const MaterialParam& p, const std::vector<Texture>& textures, const Vec2& uv, float lod) {
  if (p.texture < 0) return p.constant.x;
  const Vec3 t = sample(p, textures, uv, lod);
  // A greyscale texture samples as (g, g, g), so this is g itself for it.
  return p.constant.x * ((t.x + t.y + t.z) / 3.0f);
}

}  // namespace zrak
