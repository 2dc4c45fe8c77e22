// The thesis's OBJ naming convention (host/scene/obj_convention.cpp): uses_obj_convention's
// own scan of the names (no Assimp), then, when a name has a suffix, load_obj_convention: the
// lights, boxes and sub-scenes zrak derives from what Assimp's OBJ reader makes of the file.
#include "host/scene/obj_convention.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = zrak::fuzz::write_input("scene.obj", data, size);
  return zrak::fuzz::expect_zrak_errors_only([&] {
    if (zrak::uses_obj_convention(path)) zrak::load_obj_convention(path);
  });
}
