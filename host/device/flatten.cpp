#include "host/device/flatten.h"

#include "host/accel/primitive.h"
#include "host/core/check.h"

#include <limits>

namespace zrak {

std::vector<DevPrimitive> flatten_primitives(const Mesh& mesh, const std::vector<Sphere3>& spheres) {
  std::vector<DevPrimitive> out;
  out.reserve(mesh.triangle_count() + spheres.size());
  for (size_t i = 0; i < mesh.triangle_count(); ++i)
    out.push_back(make_tri_accel(mesh.vertex(i, 0), mesh.vertex(i, 1), mesh.vertex(i, 2)));
  for (const Sphere3& s : spheres) out.push_back(make_sphere_primitive(s));
  return out;
}

std::vector<DevPrimitive> flatten_leaf_primitives(const std::vector<DevPrimitive>& by_id, const KdTree& tree) {
  std::vector<DevPrimitive> out(tree.leaf_primitives.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const zk_u32 id = tree.leaf_primitives[i];
    out[i] = by_id.at(id);
    out[i].b.w = ZK_AS_FLOAT(id);
  }
  return out;
}

DevTextureSet flatten_textures(const std::vector<Texture>& textures) {
  DevTextureSet set;
  for (const Texture& t : textures) {
    ZK_ASSERT(t.texels.size() == size_t(t.width) * size_t(t.height) * size_t(t.channels), "texture size");
    if (set.texels.size() + t.texels.size() > std::numeric_limits<zk_u32>::max())
      throw Error("textures hold more than 2^32 floats (" + t.path + "): too many for one texel buffer");
    DevTexture d{};
    d.offset = static_cast<zk_u32>(set.texels.size());
    d.width = static_cast<zk_u32>(t.width);
    d.height = static_cast<zk_u32>(t.height);
    d.channels = static_cast<zk_u32>(t.channels);
    d.wrap = t.wrap == TextureWrap::kRepeat ? ZK_WRAP_REPEAT : t.wrap == TextureWrap::kClamp ? ZK_WRAP_CLAMP : ZK_WRAP_MIRROR;
    set.descriptors.push_back(d);
    set.texels.insert(set.texels.end(), t.texels.begin(), t.texels.end());
  }
  return set;
}

namespace {
DevMaterialParam flatten_param(const MaterialParam& p) {
  DevMaterialParam d{};
  d.value = {p.constant.x, p.constant.y, p.constant.z, 0.0f};
  d.uv = {p.uv_scale.x, p.uv_scale.y, p.uv_offset.x, p.uv_offset.y};
  d.texture = p.texture < 0 ? ZK_NO_TEXTURE : static_cast<zk_u32>(p.texture);
  return d;
}
}  // namespace

std::vector<DevMaterial> flatten_materials(const std::vector<Material>& materials) {
  std::vector<DevMaterial> out;
  out.reserve(materials.size());
  for (const Material& m : materials)
    out.push_back({flatten_param(m.color), flatten_param(m.kd), flatten_param(m.ks), flatten_param(m.shininess),
                   flatten_param(m.kr), flatten_param(m.gloss), flatten_param(m.kt), flatten_param(m.ior),
                   flatten_param(m.absorption)});
  return out;
}

DevKdInfo flatten_kd_info(const KdTree& tree) {
  DevKdInfo info{};
  info.bounds_min = {tree.bounds.min.x, tree.bounds.min.y, tree.bounds.min.z, 0.0f};
  info.bounds_max = {tree.bounds.max.x, tree.bounds.max.y, tree.bounds.max.z, 0.0f};
  return info;
}

}  // namespace zrak
