#include "host/device/flatten.h"

#include "host/accel/primitive.h"
#include "host/core/check.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zrak {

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
    // The mips as the device walks them (kernels/lib/texture.cl, zk_next_level): each level
    // half the last, rounding down, never below 1, right after it in the buffer.
    size_t floats = t.texels.size();
    int w = t.width, h = t.height;
    for (const TextureLevel& l : t.mips) {
      w = std::max(1, w / 2), h = std::max(1, h / 2);
      ZK_ASSERT(l.width == w && l.height == h && l.texels.size() == size_t(w) * size_t(h) * size_t(t.channels),
                "mip level sizes halve");
      floats += l.texels.size();
    }
    if (set.texels.size() + floats > std::numeric_limits<zk_u32>::max())
      throw Error("textures hold more than 2^32 floats (" + t.path + "): too many for one texel buffer");
    DevTexture d{};
    d.offset = static_cast<zk_u32>(set.texels.size());
    d.width = static_cast<zk_u32>(t.width);
    d.height = static_cast<zk_u32>(t.height);
    d.channels = static_cast<zk_u32>(t.channels);
    d.wrap = t.wrap == TextureWrap::kRepeat ? ZK_WRAP_REPEAT : t.wrap == TextureWrap::kClamp ? ZK_WRAP_CLAMP : ZK_WRAP_MIRROR;
    d.levels = static_cast<zk_u32>(1 + t.mips.size());
    set.descriptors.push_back(d);
    set.texels.insert(set.texels.end(), t.texels.begin(), t.texels.end());
    for (const TextureLevel& l : t.mips) set.texels.insert(set.texels.end(), l.texels.begin(), l.texels.end());
  }
  return set;
}

namespace {
DevMaterialParam flatten_param(const MaterialParam& p) {
  DevMaterialParam d{};
  d.value = {p.constant.x, p.constant.y, p.constant.z, 0.0f};
  d.uv = {p.uv_scale.x, p.uv_scale.y, p.uv_offset.x, p.uv_offset.y};
  d.texture = p.texture < 0 ? ZK_NO_TEXTURE : static_cast<zk_u32>(p.texture);
  d.rotation = p.uv_rotation;
  d.rotation_cos = std::cos(p.uv_rotation);  // as host/scene/material.cpp computes them
  d.rotation_sin = std::sin(p.uv_rotation);
  return d;
}
}  // namespace

std::vector<DevMaterial> flatten_materials(const std::vector<Material>& materials) {
  std::vector<DevMaterial> out;
  out.reserve(materials.size());
  for (const Material& m : materials) {
    DevMaterial d{};
    d.color = flatten_param(m.color), d.kd = flatten_param(m.kd), d.ks = flatten_param(m.ks);
    d.shininess = flatten_param(m.shininess), d.kr = flatten_param(m.kr), d.gloss = flatten_param(m.gloss);
    d.kt = flatten_param(m.kt), d.ior = flatten_param(m.ior), d.absorption = flatten_param(m.absorption);
    d.emission = flatten_param(m.emission), d.occlusion = flatten_param(m.occlusion);
    d.normal_map = flatten_param(m.normal_map), d.alpha = flatten_param(m.alpha);
    d.alpha_mode = m.alpha_mode == AlphaMode::kMask ? ZK_ALPHA_MASK
                   : m.alpha_mode == AlphaMode::kBlend ? ZK_ALPHA_BLEND
                                                        : ZK_ALPHA_OPAQUE;
    d.alpha_cutoff = m.alpha_cutoff;
    out.push_back(d);
  }
  return out;
}

DevSubScenes layout_sub_scenes(const std::vector<SubSceneAccel>& subs) {
  DevSubScenes out;
  uint64_t prims = 0, tris = 0, spheres = 0, nodes = 0, leaves = 0;
  for (const SubSceneAccel& a : subs) {
    DevSubScenes::Span span;
    span.node_base = static_cast<uint32_t>(nodes);
    span.leaf_base = static_cast<uint32_t>(leaves);
    span.prim_base = static_cast<uint32_t>(prims);
    span.tri_base = static_cast<uint32_t>(tris);
    span.sphere_base = static_cast<uint32_t>(spheres);
    span.triangle_count = a.triangle_count;
    span.primitive_count = a.primitive_count();
    span.bounds = a.tree.bounds;
    out.spans.push_back(span);
    nodes += a.tree.nodes.size();
    leaves += a.tree.leaf_primitives.size();
    prims += a.primitive_count();
    tris += a.triangle_count;
    spheres += a.primitive_count() - a.triangle_count;
    if (prims >= ZK_MISS || nodes >= ZK_MISS || leaves >= ZK_MISS)
      throw Error("the sub-scenes hold more primitives, nodes or leaf entries than 32-bit indices number");
  }
  out.node_count = nodes;
  out.leaf_count = leaves;
  return out;
}

void write_sub_scene_records(const std::vector<SubSceneAccel>& subs, const DevSubScenes& layout, DevKdNode* nodes,
                             DevPrimitive* leaves) {
  ZK_ASSERT(layout.spans.size() == subs.size(), "a layout of other sub-scenes");
  // Slices of at most 64K records, so that one big tree keeps every core busy too.
  constexpr size_t kSlice = size_t(1) << 16;
  struct Job {
    size_t sub, begin, end;
    bool leaves;
  };
  std::vector<Job> jobs;
  for (size_t s = 0; s < subs.size(); ++s) {
    const KdTree& tree = subs[s].tree;
    for (size_t i = 0; i < tree.nodes.size(); i += kSlice) jobs.push_back({s, i, std::min(i + kSlice, tree.nodes.size()), false});
    for (size_t i = 0; i < tree.leaf_primitives.size(); i += kSlice)
      jobs.push_back({s, i, std::min(i + kSlice, tree.leaf_primitives.size()), true});
  }
  run_in_parallel(jobs.size(), [&](size_t j) {
    const Job& job = jobs[j];
    const SubSceneAccel& a = subs[job.sub];
    const DevSubScenes::Span& span = layout.spans[job.sub];
    if (!job.leaves) {
      std::copy(a.tree.nodes.begin() + job.begin, a.tree.nodes.begin() + job.end, nodes + span.node_base + job.begin);
      return;
    }
    DevPrimitive* out = leaves + span.leaf_base;
    for (size_t i = job.begin; i < job.end; ++i) {
      const zk_u32 id = a.tree.leaf_primitives[i];
      ZK_ASSERT(id < a.primitives.size(), "a leaf entry past the sub-scene's primitives");
      out[i] = a.primitives[id];
      out[i].b.w = ZK_AS_FLOAT(id);
    }
  });
}

DevSubScenes flatten_sub_scenes(const std::vector<SubSceneAccel>& subs) {
  DevSubScenes out = layout_sub_scenes(subs);
  out.nodes.resize(out.node_count);
  out.leaves.resize(out.leaf_count);
  write_sub_scene_records(subs, out, out.nodes.data(), out.leaves.data());
  return out;
}

std::vector<DevInstance> flatten_instances(const DevSubScenes& subs, const std::vector<InstancePlacement>& instances) {
  std::vector<DevInstance> out;
  out.reserve(instances.size());
  uint64_t id = 0;
  for (size_t i = 0; i < instances.size(); ++i) {
    const InstancePlacement& p = instances[i];
    ZK_ASSERT(p.sub_scene < subs.spans.size(), "an instance of a sub-scene that does not exist");
    check_instance_transform(p.world_from_object, "instance " + std::to_string(i));
    const DevSubScenes::Span& s = subs.spans[p.sub_scene];
    const glm::mat4 object_from_world = glm::inverse(p.world_from_object);
    DevInstance d{};
    for (int r = 0; r < 3; ++r)  // glm is column-major: m[column][row]
      d.object_from_world[r] = {object_from_world[0][r], object_from_world[1][r], object_from_world[2][r],
                                object_from_world[3][r]};
    d.bounds_min = {s.bounds.min.x, s.bounds.min.y, s.bounds.min.z, 0.0f};
    d.bounds_max = {s.bounds.max.x, s.bounds.max.y, s.bounds.max.z, 0.0f};
    d.node_base = s.node_base;
    d.leaf_base = s.leaf_base;
    d.id_base = static_cast<zk_u32>(id);
    d.prim_base = s.prim_base;
    d.tri_base = s.tri_base;
    d.tri_count = s.triangle_count;
    d.sphere_base = s.sphere_base;
    d.material = p.material;
    out.push_back(d);
    id += s.primitive_count;
    if (id >= ZK_MISS) throw Error("the instances hold more primitives than 32-bit hit ids number");
  }
  return out;
}

DevKdInfo flatten_kd_info(const KdTree& tree) {
  DevKdInfo info{};
  info.bounds_min = {tree.bounds.min.x, tree.bounds.min.y, tree.bounds.min.z, 0.0f};
  info.bounds_max = {tree.bounds.max.x, tree.bounds.max.y, tree.bounds.max.z, 0.0f};
  return info;
}

namespace {
zk_f4 f4(const Vec3& v, float w = 0.0f) { return {v.x, v.y, v.z, w}; }
}  // namespace

std::vector<DevLight> flatten_lights(const std::vector<Light>& lights, const std::string& source) {
  std::vector<DevLight> out;
  for (const Light& l : lights) {
    DevLight d{};
    d.color = f4(l.color, ZK_AS_FLOAT(static_cast<zk_u32>(std::max(0, l.samples))));
    d.edge_u = f4(l.edge_u);
    d.edge_v = f4(l.edge_v);
    switch (l.type) {
      case LightType::kPoint: d.position = f4(l.position, ZK_AS_FLOAT(ZK_LIGHT_POINT)); break;
      case LightType::kRectangle: d.position = f4(l.position, ZK_AS_FLOAT(ZK_LIGHT_RECTANGLE)); break;
      case LightType::kSphere:
        d.position = f4(l.position, ZK_AS_FLOAT(ZK_LIGHT_SPHERE));
        d.edge_u = f4(Vec3(0.0f), l.radius);
        break;
      case LightType::kDisk:
        if (!(glm::length(l.normal) > 0.0f)) throw InputError(source, "light '" + l.name + "': a disk needs a normal");
        d.position = f4(l.position, ZK_AS_FLOAT(ZK_LIGHT_DISK));
        d.edge_u = f4(glm::normalize(l.normal), l.radius);
        break;
    }
    out.push_back(d);
  }
  return out;
}

DevShading flatten_shading(const std::vector<SceneGeometry>& geometry) {
  DevShading out;
  const bool any_tangents = std::any_of(geometry.begin(), geometry.end(),
                                        [](const SceneGeometry& g) { return !g.mesh.tangents.empty(); });
  for (const SceneGeometry& g : geometry) {
    const uint32_t base = static_cast<uint32_t>(out.positions.size());
    for (const Vec3& v : g.mesh.positions) out.positions.push_back(f4(v));
    for (const Vec3& v : g.mesh.normals) out.normals.push_back(f4(v));
    for (size_t i = 0; i < g.mesh.positions.size(); ++i) out.uvs.push_back(g.mesh.uvs.empty() ? Vec2(0.0f) : g.mesh.uvs[i]);
    if (any_tangents)
      for (size_t i = 0; i < g.mesh.positions.size(); ++i) {
        const Vec4 t = g.mesh.tangents.empty() ? Vec4(0.0f) : g.mesh.tangents[i];
        out.tangents.push_back({t.x, t.y, t.z, t.w});
      }
    for (const glm::uvec3& t : g.mesh.triangles) out.triangles.emplace_back(t + glm::uvec3(base), 0u);
    for (const Sphere3& sp : g.spheres) out.spheres.push_back(f4(sp.center, sp.radius));
    out.prim_material.insert(out.prim_material.end(), g.material.begin(), g.material.end());
  }
  return out;
}

DevFrame flatten_frame(const RenderSettings& settings, const PinholeCamera& camera, zk_u32 light_count,
                       zk_u32 instance_count, float ray_epsilon) {
  DevFrame frame{};
  frame.eye = f4(camera.eye);
  frame.forward = f4(camera.forward);
  frame.right = f4(camera.right);
  frame.up = f4(camera.up);
  frame.ambient = f4(settings.ambient);
  frame.background = f4(settings.background);
  if (settings.sky) {
    frame.sky_zenith = f4(settings.sky_zenith, 1.0f);
    frame.sky_up = f4(glm::normalize(settings.sky_up));
  }
  frame.width = static_cast<zk_u32>(settings.width);
  frame.height = static_cast<zk_u32>(settings.height);
  frame.spp = static_cast<zk_u32>(settings.samples_per_pixel);
  frame.seed = settings.seed;
  frame.light_count = light_count;
  frame.area_samples = static_cast<zk_u32>(std::max(1, settings.area_light_samples));
  frame.instance_count = instance_count;
  frame.ray_epsilon = ray_epsilon;
  frame.max_depth = static_cast<zk_u32>(std::max(0, settings.max_depth));
  frame.glossy_samples = static_cast<zk_u32>(std::max(1, settings.glossy_samples));
  frame.min_weight = settings.min_weight;
  frame.first_sample = static_cast<zk_u32>(std::max(0, settings.first_sample));
  frame.jitter = settings.jitter || settings.samples_per_pixel > 1 || settings.first_sample > 0 ? 1u : 0u;
  frame.shadow_mode = settings.shadows == ShadowMode::kFiltered ? ZK_SHADOWS_FILTERED : ZK_SHADOWS_OPAQUE;
  // A pixel's angle as seen from the eye at the image's centre (Ray Tracing Gems 2019, ch. 20:
  // atan(2 tan(fov_y / 2) / height)); `up` is the image plane's half height at distance 1.
  frame.pixel_spread = std::atan(2.0f * glm::length(camera.up) / static_cast<float>(std::max(1, settings.height)));
  return frame;
}

}  // namespace zrak
