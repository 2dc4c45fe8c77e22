cmake_minimum_required(VERSION 3.20)
project(zrak VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Kernels target OpenCL 1.2 (NVIDIA's level); the host headers must agree.
add_compile_definitions(CL_TARGET_OPENCL_VERSION=120)

find_package(Threads REQUIRED)
find_package(OpenCL REQUIRED)
find_package(glm REQUIRED)
find_package(assimp REQUIRED)
# OpenImageIO through pkg-config: Debian 12's CMake package for it names OpenCV include
# paths and tool binaries that a plain libopenimageio-dev install does not have.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(PNG REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
# Embree 3 is the reference the tests check traversal against (and `zrak bench` compares
# with). tools/install-deps.sh installs it; building without it is a choice, never silent.
option(ZRAK_WITHOUT_EMBREE "Build without the Embree reference (drops the Embree tests and bench columns)" OFF)
if(NOT ZRAK_WITHOUT_EMBREE)
  find_package(embree 3 QUIET)
  if(NOT embree_FOUND)
    message(FATAL_ERROR "zrak: Embree 3 not found (apt-get install libembree-dev, or run tools/install-deps.sh); "
                        "configure with -DZRAK_WITHOUT_EMBREE=ON to build without the reference")
  endif()
  message(STATUS "zrak: Embree ${embree_VERSION}: reference traversal and benchmarks enabled")
endif()

enable_testing()

# libFuzzer targets (tests/fuzz/README.md; `make fuzz`): clang only, and every library built
# with coverage, ASan and UBSan. Off by default: the normal build is untouched.
option(ZRAK_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; instruments everything)" OFF)
if(ZRAK_FUZZ)
  include(tests/fuzz/instrument.cmake)
endif()

add_subdirectory(kernels)  # before host/: defines ZRAK_EMBEDDED_KERNELS_CPP
add_subdirectory(host)
# The demos: their scenes (no window; the CLI's bench and the tests use them), then the app.
add_subdirectory(demos/scenes)
add_subdirectory(demos)
add_subdirectory(tools)
add_subdirectory(tests)
if(ZRAK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
