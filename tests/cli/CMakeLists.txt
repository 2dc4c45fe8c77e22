# Runs the zrak binary on bad input: each must exit non-zero (not crash) with its message.
set(ZRAK_BIN $<TARGET_FILE:zrak>)
set(BAD ${CMAKE_CURRENT_BINARY_DIR}/bad)
file(MAKE_DIRECTORY ${BAD})
file(WRITE ${BAD}/odd_size_rays.bin "0123456789")
file(WRITE ${BAD}/no_rays.bin "")
file(WRITE ${BAD}/one_triangle.obj "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")

function(zrak_cli_failure name regex)
  add_test(NAME "cli: ${name}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh "${regex}" ${ARGN})
  set_tests_properties("cli: ${name}" PROPERTIES
    ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache")
endfunction()

zrak_cli_failure("trace: missing mesh" "nope\\.obj: cannot open file"
  ${ZRAK_BIN} trace --mesh ${BAD}/nope.obj --rays ${BAD}/no_rays.bin --out ${BAD}/hits.bin)
zrak_cli_failure("trace: rays file of the wrong size" "odd_size_rays\\.bin: size 10 bytes is not a multiple of 32"
  ${ZRAK_BIN} trace --mesh ${BAD}/one_triangle.obj --rays ${BAD}/odd_size_rays.bin --out ${BAD}/hits.bin)
zrak_cli_failure("render: bad size" "--size 'ten' is not WxH"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD}/x.png --size ten)
zrak_cli_failure("trace: no such device" "no device name contains it; found:"
  ${ZRAK_BIN} trace --mesh ${BAD}/one_triangle.obj --rays ${BAD}/no_rays.bin --out ${BAD}/hits.bin --device no-such-device-xyz)
zrak_cli_failure("trace: device index out of range" "no device with that index; found:"
  ${ZRAK_BIN} trace --mesh ${BAD}/one_triangle.obj --rays ${BAD}/no_rays.bin --out ${BAD}/hits.bin --device 99)

add_test(NAME "cli: trace round trip" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/trace_roundtrip.sh
  ${ZRAK_BIN} ${CMAKE_CURRENT_BINARY_DIR}/roundtrip)
set_tests_properties("cli: trace round trip" PROPERTIES
  ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache")

# No OpenCL platform at all (the ICD loader pointed at an empty vendor list).
add_test(NAME "cli: devices: no OpenCL platform" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh
  "no OpenCL platform found: install an OpenCL driver" ${ZRAK_BIN} devices)
set_tests_properties("cli: devices: no OpenCL platform" PROPERTIES ENVIRONMENT "OCL_ICD_VENDORS=${BAD}/no-vendors")

# A kernel that does not compile, read through ZRAK_KERNEL_DIR: the device's build log names
# the real file and line.
file(COPY ${PROJECT_SOURCE_DIR}/kernels/ DESTINATION ${BAD}/broken-kernels FILES_MATCHING PATTERN "*.cl" PATTERN "*.h")
file(APPEND ${BAD}/broken-kernels/stages/intersect_any.cl "__kernel void broken(__global uint* x) { x[0] = undeclared_thing; }\n")
add_test(NAME "cli: render: a kernel that fails to build" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh
  "build log:.*kernels/stages/intersect_any\\.cl:[0-9]+:[0-9]+: .*undeclared_thing"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD}/never.png --size 8)
set_tests_properties("cli: render: a kernel that fails to build" PROPERTIES
  ENVIRONMENT "ZRAK_KERNEL_DIR=${BAD}/broken-kernels;ZRAK_NO_CACHE=1")
