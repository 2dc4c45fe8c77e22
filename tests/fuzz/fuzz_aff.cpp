// BART's AFF scenes (host/animated/aff.cpp): the bytes as scene.aff beside a 2x2 texture
// (tex.ppm) and an includable file (inc.aff, one polygon), then every frame's transforms.
#include "host/animated/aff.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  zrak::fuzz::write_fixture("tex.ppm", zrak::fuzz::tiny_ppm());
  zrak::fuzz::write_fixture("inc.aff", "p 3\n0 0 0\n1 0 0\n0 1 0\n");
  const std::string path = zrak::fuzz::write_input("scene.aff", data, size);
  return zrak::fuzz::expect_zrak_errors_only([&] {
    zrak::AffScene aff = zrak::load_aff(path);
    // What `zrak bart` does per frame; a few frames, not all 2^30 a file may declare.
    const int frames = aff.frame_count;
    for (int f : {0, frames / 2, frames - 1}) aff.apply(aff.frame_time(f), aff.scene);
  });
}
