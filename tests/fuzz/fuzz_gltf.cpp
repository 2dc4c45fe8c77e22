// glTF animation (host/anim/gltf_channels.cpp): zrak's own GLB/JSON/buffer reader and its
// samplers and accessors, every node mapped to itself; then, for a file that passes, the
// whole character load (Assimp's glTF reader, the node mapping, skins cut into rigid parts).
// The bytes are a .glb when they start with "glTF", else a .gltf (buffers as data URIs).
#include <cstring>
#include <numeric>

#include "host/anim/character_import.h"
#include "host/anim/gltf_channels.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = zrak::fuzz::write_input(glb ? "fuzz.glb" : "fuzz.gltf", data, size);
  return zrak::fuzz::expect_zrak_errors_only([&] {
    const zrak::gltf::File file = zrak::gltf::read_file(path);
    const size_t nodes = file.doc.is_object() && file.doc.contains("nodes") && file.doc["nodes"].is_array()
                             ? file.doc["nodes"].size() : 0;
    std::vector<int> identity(nodes);
    std::iota(identity.begin(), identity.end(), 0);
    for (const zrak::Clip& clip : zrak::gltf::read_clips(file, identity)) {
      std::vector<zrak::LocalTransform> local(nodes);
      for (double t : {0.0, 0.5 * clip.duration, clip.duration}) clip.apply(t, local);
    }
    zrak::Scene scene;
    zrak::CharacterParts parts;
    zrak::Character c = zrak::load_character(path, scene, &parts);
    for (double t : {0.0, 0.5, 1e3}) c.pose(t);
  });
}
