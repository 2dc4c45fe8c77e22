# Two Catch2 binaries: host tests link no OpenCL; [cl] tests run on an OpenCL device
# (PoCL in CI). No OpenCL platform is a failure of the [cl] tests, never a skip.
find_package(Catch2 2 REQUIRED)
include(Catch)

set(ZRAK_TEST_DEFS
  ZRAK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ZRAK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

file(GLOB_RECURSE ZRAK_HOST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/*_test.cpp)
add_executable(zrak_host_tests support/catch_main.cpp support/test_meshes.cpp ${ZRAK_HOST_TEST_SOURCES})
target_link_libraries(zrak_host_tests PRIVATE zrak_animated zrak_device zrak_accel Catch2::Catch2
  PkgConfig::OIIO)  # image_io_test reads back what zrak wrote with OpenImageIO itself
# The demos' key mapping and scripts: no OpenCL, no GL.
target_link_libraries(zrak_host_tests PRIVATE zrak_demo_input)
# The thesis's FPS table `zrak bench --demos` prints beside its own (tests/host/tools/).
target_link_libraries(zrak_host_tests PRIVATE zrak_thesis_fps)
# The .zsum slices of `zrak render --sums` and `zrak merge` (tests/host/tools/zsum_test.cpp).
target_link_libraries(zrak_host_tests PRIVATE zrak_zsum)
target_include_directories(zrak_host_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(zrak_host_tests PRIVATE ${ZRAK_TEST_DEFS})
# --warn NoTests: a CTest entry whose name matches no test case fails instead of passing
# with "No tests ran" (names with ';' once split into entries that ran nothing).
catch_discover_tests(zrak_host_tests TEST_PREFIX "host: " EXTRA_ARGS --warn NoTests)

file(GLOB_RECURSE ZRAK_CL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cl/*_test.cpp)
add_executable(zrak_cl_tests support/catch_main.cpp support/test_meshes.cpp support/cl_fixture.cpp
  ${ZRAK_CL_TEST_SOURCES})
target_link_libraries(zrak_cl_tests PRIVATE zrak_render zrak_animated Catch2::Catch2)
if(TARGET zrak_embree)
  target_link_libraries(zrak_cl_tests PRIVATE zrak_embree)
endif()
target_link_libraries(zrak_cl_tests PRIVATE zrak_demos)
target_include_directories(zrak_cl_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(zrak_cl_tests PRIVATE ${ZRAK_TEST_DEFS})
# Tests share one kernel cache in the build tree (the first test compiles, the rest load).
# The [multi] tests need two devices: below.
catch_discover_tests(zrak_cl_tests TEST_PREFIX "cl: " EXTRA_ARGS --warn NoTests TEST_SPEC "~[multi]"
  PROPERTIES ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache")
# One frame on two devices of one kind (tests/cl/multi_device_test.cpp): PoCL lists a CPU
# device per entry of POCL_DEVICES, so CPU-only CI has two. (The second variable in
# ENVIRONMENT_MODIFICATION: see "cl width 1:" below.)
catch_discover_tests(zrak_cl_tests TEST_PREFIX "cl two devices: " EXTRA_ARGS --warn NoTests
  TEST_SPEC "[multi]~[oclgrind]"
  PROPERTIES ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache"
  ENVIRONMENT_MODIFICATION "POCL_DEVICES=set:pthread pthread")
# Devices of unlike arithmetic: Oclgrind (tools/install-deps.sh installs it; missing, the
# test fails saying so) beside the system's drivers, through an ICD list in the build tree.
find_file(ZRAK_OCLGRIND_ICD liboclgrind-rt-icd.so PATHS /usr/lib/oclgrind /usr/lib/x86_64-linux-gnu/oclgrind
  NO_DEFAULT_PATH)
if(NOT ZRAK_OCLGRIND_ICD)
  set(ZRAK_OCLGRIND_ICD /usr/lib/oclgrind/liboclgrind-rt-icd.so)
endif()
set(ZRAK_OCLGRIND_ICD_DIR ${CMAKE_BINARY_DIR}/oclgrind-icd)
file(WRITE ${ZRAK_OCLGRIND_ICD_DIR}/oclgrind.icd "${ZRAK_OCLGRIND_ICD}\n")
file(GLOB ZRAK_SYSTEM_ICDS /etc/OpenCL/vendors/*.icd)
if(ZRAK_SYSTEM_ICDS)
  file(COPY ${ZRAK_SYSTEM_ICDS} DESTINATION ${ZRAK_OCLGRIND_ICD_DIR})
endif()
catch_discover_tests(zrak_cl_tests TEST_PREFIX "cl oclgrind: " EXTRA_ARGS --warn NoTests TEST_SPEC "[oclgrind]"
  PROPERTIES ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache"
  ENVIRONMENT_MODIFICATION "OCL_ICD_VENDORS=set:${ZRAK_OCLGRIND_ICD_DIR}")
# The renderer's and the ray queries' tests once more at packet width 1: the one-ray
# traversal GPUs take (CPUs take 16-ray packets by default, so the tests above would not
# see a fault in it). traversal_test and animated_scene_test cover widths 1, 8 and 16
# themselves. The second variable goes in ENVIRONMENT_MODIFICATION: catch_discover_tests
# splits a value holding two, "A=1;B=2", into an ENVIRONMENT of A=1 and a stray property
# named B=2 (these once ran at the default width so).
catch_discover_tests(zrak_cl_tests TEST_PREFIX "cl width 1: " EXTRA_ARGS --warn NoTests
  TEST_SPEC "renderer:*,instances:*,deforming:*,demos:*,preview:*,camera:*,[embree]"
  PROPERTIES ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache"
  ENVIRONMENT_MODIFICATION "ZRAK_PACKET_WIDTH=set:1")

# The CLI as a user runs it: bad input gives one message and a non-zero exit.
add_subdirectory(cli)
