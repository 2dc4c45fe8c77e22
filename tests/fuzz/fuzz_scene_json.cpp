// zrak's JSON scene files (host/scene/scene_json.cpp over json_document.cpp): the bytes as
// scene.json in a directory that also holds a one-triangle OBJ (tri.obj) and a 2x2 texture
// (tex.ppm), so that meshes, textures and includes (of scene.json itself: a cycle) resolve.
#include "host/scene/scene_json.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  zrak::fuzz::write_fixture("tri.obj", zrak::fuzz::tiny_obj());
  zrak::fuzz::write_fixture("tex.ppm", zrak::fuzz::tiny_ppm());
  const std::string path = zrak::fuzz::write_input("scene.json", data, size);
  return zrak::fuzz::expect_zrak_errors_only([&] { zrak::load_scene_json_full(path); });
}
