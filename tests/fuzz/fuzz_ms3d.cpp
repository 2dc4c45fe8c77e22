// MilkShape 3D characters (host/anim/character_import.cpp): zrak's header check, Assimp's
// MS3D reader, then zrak's skeleton, clips and rigid split of the skin, and poses in time.
#include "host/anim/character_import.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = zrak::fuzz::write_input("fuzz.ms3d", data, size);
  return zrak::fuzz::expect_zrak_errors_only([&] {
    zrak::Scene scene;
    zrak::CharacterParts parts;
    zrak::Character c = zrak::load_character(path, scene, &parts);
    for (double t : {0.0, 0.5, 1e3}) c.pose(t);
    c.cycle_all();
    c.pose(2.0);
  });
}
