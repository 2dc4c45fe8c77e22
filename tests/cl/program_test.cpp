// The OpenCL layer: kernel source expansion, the program cache, build errors, device choice.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "host/cl/kernel_source.h"
#include "host/cl/program.h"
#include "kernels/shared/zrak_shared.h"
#include "tests/support/cl_fixture.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_meshes.h"

using namespace zrak;
using zrak::test::TempDir;
namespace fs = std::filesystem;

namespace {

// Sets an environment variable for the scope of one test.
struct ScopedEnv {
  std::string name;
  ScopedEnv(const char* n, const std::string& value) : name(n) { setenv(n, value.c_str(), 1); }
  ~ScopedEnv() { unsetenv(name.c_str()); }
};

const char* kTinySource = "__kernel void add_one(__global uint* x) { x[get_global_id(0)] += 1u; }\n";

}  // namespace

TEST_CASE("kernel source: includes expanded once each, #line markers name real files", "[cl]") {
  const std::string src = expand_kernel_source(test::source_path("kernels"), "zrak.cl");
  CHECK(src.find("#line 1 \"kernels/shared/zrak_shared.h\"") != std::string::npos);
  CHECK(src.find("#line 1 \"kernels/stages/intersect_closest.cl\"") != std::string::npos);
  CHECK(src.find("#include \"") == std::string::npos);  // (the host-only <cstdint> branch stays)
  // The embedded copy is the same expansion of the same files.
  CHECK(src == std::string(embedded_kernel_source()));

  TempDir dir;
  std::ofstream(dir.path() / "root.cl") << "#include \"a.h\"\n#include \"a.h\"\nint x;\n#include \"missing.h\"\n";
  std::ofstream(dir.path() / "a.h") << "int a;\n";
  try {
    expand_kernel_source(dir.path().string(), "root.cl");
    FAIL("a missing include must be an error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("kernels/root.cl:4") != std::string::npos);
    CHECK(std::string(e.what()).find("missing.h") != std::string::npos);
  }
}

TEST_CASE("a kernel that fails to build reports the device's build log with the file and line", "[cl]") {
  ClContext& cl = test_cl_context();
  ScopedEnv off("ZRAK_NO_CACHE", "1");
  const std::string bad = "#line 7 \"kernels/stages/broken.cl\"\n__kernel void f(__global uint* x) { x[0] = y; }\n";
  try {
    Program p(cl, bad, "-cl-std=CL1.2");
    FAIL("the build must fail");
  } catch (const KernelBuildError& e) {
    const std::string msg = e.what();
    CAPTURE(msg);
    CHECK(msg.find("build log") != std::string::npos);
    CHECK(msg.find("broken.cl:7") != std::string::npos);
  }
}

TEST_CASE("program cache: cold build stores, warm build loads, corrupt entries are rebuilt", "[cl]") {
  ClContext& cl = test_cl_context();
  TempDir dir;
  ScopedEnv cache("ZRAK_CACHE_DIR", dir.path().string());

  const Program cold(cl, kTinySource, "-cl-std=CL1.2");
  CHECK_FALSE(cold.from_cache());
  REQUIRE(fs::exists(cold.cache_path()));
  CHECK(fs::path(cold.cache_path()).parent_path() == dir.path());
  const Program warm(cl, kTinySource, "-cl-std=CL1.2");
  CHECK(warm.from_cache());
  CHECK(warm.cache_path() == cold.cache_path());

  // Another option string is another entry.
  const Program other(cl, kTinySource, "-cl-std=CL1.2 -DZK_UNUSED=1");
  CHECK_FALSE(other.from_cache());
  CHECK(other.cache_path() != cold.cache_path());

  // Corrupt the entry: flip bytes in the middle, then truncate. Each time: rebuilt, works.
  for (int damage = 0; damage < 2; ++damage) {
    const auto size = fs::file_size(cold.cache_path());
    if (damage == 0) {
      std::fstream f(cold.cache_path(), std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(static_cast<std::streamoff>(size / 2));
      f.write("\xde\xad\xbe\xef", 4);
    } else {
      fs::resize_file(cold.cache_path(), size / 3);
    }
    const Program rebuilt(cl, kTinySource, "-cl-std=CL1.2");
    CHECK_FALSE(rebuilt.from_cache());
    ClBuffer<zk_u32> x(cl, 4);
    x.upload(cl, std::vector<zk_u32>{1, 2, 3, 4});
    Kernel k(rebuilt, "add_one");
    k.set_args(x);
    k.run(cl, 4);
    CHECK(x.download(cl) == std::vector<zk_u32>{2, 3, 4, 5});
    CHECK(Program(cl, kTinySource, "-cl-std=CL1.2").from_cache());  // and stored afresh
  }

  // No temporary files left behind.
  for (const auto& entry : fs::directory_iterator(dir.path()))
    CHECK(entry.path().extension() == ".clbin");

  ScopedEnv off("ZRAK_NO_CACHE", "1");
  const Program uncached(cl, kTinySource, "-cl-std=CL1.2");
  CHECK_FALSE(uncached.from_cache());
  CHECK(uncached.cache_path().empty());
}

TEST_CASE("device choice: index, substring, ZRAK_DEVICE, and a clear error listing the devices", "[cl]") {
  const std::vector<DeviceInfo> all = list_devices();
  REQUIRE_FALSE(all.empty());
  CHECK(select_device("0").device == all[0].device);
  const std::string part = all[0].name.substr(0, 4);
  CHECK(select_device(part).name.find(part) != std::string::npos);
  {
    ScopedEnv env("ZRAK_DEVICE", "0");
    CHECK(select_device("").device == all[0].device);
  }
  try {
    select_device("no-such-device-xyz");
    FAIL("must throw");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find(all[0].name) != std::string::npos);
  }
  CHECK_THROWS_AS(select_device("999"), Error);
}

TEST_CASE("a buffer larger than the device's allocation limit is a clear error", "[cl]") {
  ClContext& cl = test_cl_context();
  const size_t too_many = static_cast<size_t>(cl.device().max_alloc_bytes / sizeof(zk_u32)) + 1;
  try {
    ClBuffer<zk_u32> b(cl, too_many);
    FAIL("must throw");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("maximum allocation") != std::string::npos);
  }
}
