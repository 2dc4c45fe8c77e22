// Shared by the libFuzzer targets in this folder (README.md): a private directory per process
// for the parsers that only read files, and the rule every target follows — zrak::Error (and
// so InputError) is the expected answer to bad input; anything else escapes and is a finding
// (libFuzzer reports the uncaught exception as a crash, as it does ASan's and UBSan's reports).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "host/core/check.h"

namespace zrak::fuzz {

// A directory of this process's own, removed at exit; made on first use.
inline const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path base = std::filesystem::temp_directory_path() /
                                 ("zrak-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(base);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() /
                                      ("zrak-fuzz-" + std::to_string(getpid())),
                                  ec);
    });
    return base;
  }();
  return dir;
}

// Writes `size` bytes to work_dir()/name and returns the path.
inline std::string write_input(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = (work_dir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

// Writes a fixed helper file (a small model or texture a fuzzed file may refer to) once.
inline void write_fixture(const std::string& name, const std::string& bytes) {
  const std::filesystem::path path = work_dir() / name;
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return;
  std::ofstream(path, std::ios::binary) << bytes;
}

// Runs `parse`; zrak::Error is a proper answer to bad input, everything else propagates.
template <typename F>
int expect_zrak_errors_only(F&& parse) {
  try {
    parse();
  } catch (const zrak::Error&) {
  }
  return 0;
}

// A 2x2 binary PPM (P6), for textures a fuzzed scene names.
inline std::string tiny_ppm() {
  std::string s = "P6\n2 2\n255\n";
  const unsigned char px[12] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
  s.append(reinterpret_cast<const char*>(px), sizeof px);
  return s;
}

inline const char* tiny_obj() { return "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n"; }

}  // namespace zrak::fuzz
