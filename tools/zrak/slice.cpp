// One slice of a render's samples as pixel sums (slice.h).
#include "tools/zrak/slice.h"

#include <regex>
#include <type_traits>
#include <vector>

#include "host/accel/ray_sets.h"
#include "host/core/check.h"
#include "host/device/flatten.h"
#include "tools/zrak/zsum.h"

namespace zrak::cli {
namespace {

class Hasher {
 public:
  void bytes(const void* p, size_t n) { h_ = fnv1a64(p, n, h_); }
  template <typename T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "hashed as bytes");
    bytes(&v, sizeof v);
  }
  template <typename T>
  void array(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable<T>::value, "hashed as bytes");
    value(static_cast<uint64_t>(v.size()));  // so that [a][bc] and [ab][c] differ
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
  }
  void mesh_object(const MeshObject& m) {
    array(m.mesh.positions);
    array(m.mesh.normals);
    array(m.mesh.uvs);
    array(m.mesh.triangles);
    value(m.world_from_object);
    array(m.triangle_material);
  }
  void sphere(const Sphere& s) {
    value(s.center);
    value(s.radius);
    value(s.material);
  }
  uint64_t get() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ull;
};

}  // namespace

SampleSlice parse_sample_slice(const std::string& spec, int total) {
  SampleSlice s{0, static_cast<uint32_t>(total), static_cast<uint32_t>(total)};
  if (spec.empty()) return s;
  static const std::regex pattern(R"((\d{1,9}):(\d{1,9}))");
  std::smatch m;
  const std::string expected = "expected A:B, samples A up to B (excluded), 0 <= A < B <= " + std::to_string(total) +
                               " (the render's samples per pixel, --spp)";
  if (!std::regex_match(spec, m, pattern)) throw Error("--samples '" + spec + "': " + expected);
  const long first = std::stol(m[1]), end = std::stol(m[2]);
  if (!(first < end && end <= total)) throw Error("--samples '" + spec + "': " + expected);
  s.first = static_cast<uint32_t>(first);
  s.end = static_cast<uint32_t>(end);
  return s;
}

RenderSettings slice_settings(const RenderSettings& full, const SampleSlice& slice) {
  RenderSettings s = full;
  s.samples_per_pixel = static_cast<int>(slice.end - slice.first);
  s.first_sample = static_cast<int>(slice.first);
  // A render of one sample draws it through the pixel centre; of more, jittered: each of its
  // slices draws its samples as the whole render does (flatten_frame jitters any slice of
  // more than one sample or past sample 0 anyway; this covers the slice 0:1 of N > 1).
  s.jitter = full.jitter || full.samples_per_pixel > 1;
  return s;
}

uint64_t scene_hash(const Scene& scene, const RenderSettings& full) {
  Hasher h;
  RenderSettings settings = full;  // how samples are drawn is the header's business, not the scene's
  settings.samples_per_pixel = 1;
  settings.first_sample = 0;
  settings.jitter = false;
  settings.seed = 0;
  const DevFrame frame =
      flatten_frame(settings, pinhole_from(scene.camera, settings.width, settings.height),
                    static_cast<zk_u32>(scene.lights.size()), static_cast<zk_u32>(scene.instances.size()), 0.0f);
  h.value(frame);
  h.array(flatten_materials(scene.materials));
  h.array(flatten_lights(scene.lights, scene.source));
  h.value(static_cast<uint64_t>(scene.textures.size()));
  for (const Texture& t : scene.textures) {
    h.value(t.width);
    h.value(t.height);
    h.value(t.channels);
    h.value(t.wrap);
    h.array(t.texels);
  }
  h.value(static_cast<uint64_t>(scene.meshes.size()));
  for (const MeshObject& m : scene.meshes) h.mesh_object(m);
  h.value(static_cast<uint64_t>(scene.spheres.size()));
  for (const Sphere& s : scene.spheres) h.sphere(s);
  h.value(static_cast<uint64_t>(scene.sub_scenes.size()));
  for (const SubScene& sub : scene.sub_scenes) {
    h.value(static_cast<uint64_t>(sub.meshes.size()));
    for (const MeshObject& m : sub.meshes) h.mesh_object(m);
    h.value(static_cast<uint64_t>(sub.spheres.size()));
    for (const Sphere& s : sub.spheres) h.sphere(s);
  }
  h.value(static_cast<uint64_t>(scene.instances.size()));
  for (const Instance& in : scene.instances) {
    h.value(in.sub_scene);
    h.value(in.world_from_object);
    h.value(in.material);
  }
  return h.get();
}

void write_slice_sums(const std::string& path, const Scene& scene, const RenderSettings& full,
                      const SampleSlice& slice, const Renderer& renderer, const std::string& device) {
  ZsumHeader h;
  h.width = static_cast<uint32_t>(full.width);
  h.height = static_cast<uint32_t>(full.height);
  h.total_samples = slice.total;
  h.first_sample = slice.first;
  h.end_sample = slice.end;
  h.seed = full.seed;
  h.scene_hash = scene_hash(scene, full);
  h.device = device;
  write_zsum(path, h, renderer.pixel_sums());
}

}  // namespace zrak::cli
