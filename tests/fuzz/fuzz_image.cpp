// Images zrak reads (host/core/image_io.cpp): an encoded image in memory, as a model's
// embedded texture is read (read_image_from_memory with the "png" hint: zrak's libpng path,
// OpenImageIO through libzrak_oiio.so for anything else), then made a texture as a file's is.
// libpng and OpenImageIO are not instrumented: libFuzzer's coverage counts zrak's side only.
#include "host/core/image_io.h"
#include "host/scene/texture.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

void read(const uint8_t* data, size_t size) {
  int width = 0, height = 0;
  const std::vector<float> rgb = zrak::read_image_from_memory("fuzz.png", data, size, "png", width, height);
  zrak::make_texture("fuzz.png", width, height, rgb, 3);
}

}  // namespace

// Loading libzrak_oiio.so (OpenImageIO and its ~260 libraries) takes seconds under ASan: done
// once here, before libFuzzer's per-input timeout runs, on a valid 1x1 grey PNG.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static const uint8_t kPng[] =
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x01\x00\x00\x00\x01\x08\x00"
      "\x00\x00\x00\x3a\x7e\x9b\x55\x00\x00\x00\x0a\x49\x44\x41\x54\x78\x9c\x63\x68\x00\x00\x00\x82\x00\x81\x77"
      "\xcd\x72\xb6\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82";
  read(kPng, sizeof kPng - 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return zrak::fuzz::expect_zrak_errors_only([&] { read(data, size); });
}
