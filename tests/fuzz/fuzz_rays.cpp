// `zrak trace`'s rays file (tools/zrak/ray_file.cpp): 8 float32 per ray, each checked.
#include "tests/fuzz/fuzz_common.h"
#include "tools/zrak/ray_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return zrak::fuzz::expect_zrak_errors_only(
      [&] { zrak::cli::parse_rays("fuzz.bin", reinterpret_cast<const char*>(data), size); });
}
