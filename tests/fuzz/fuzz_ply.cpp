// PLY files: zrak's own reader (host/scene/ply_reader.cpp), from memory.
#include "host/scene/ply_reader.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return zrak::fuzz::expect_zrak_errors_only(
      [&] { zrak::read_ply_memory("fuzz.ply", reinterpret_cast<const char*>(data), size); });
}
