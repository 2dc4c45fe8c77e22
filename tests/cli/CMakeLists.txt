# Runs the zrak binary on bad input: each must exit non-zero (not crash) with its message.
set(ZRAK_BIN $<TARGET_FILE:zrak>)
set(BAD ${CMAKE_CURRENT_BINARY_DIR}/bad)
file(MAKE_DIRECTORY ${BAD})
file(WRITE ${BAD}/odd_size_rays.bin "0123456789")
file(WRITE ${BAD}/no_rays.bin "")
file(WRITE ${BAD}/one_triangle.obj "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
file(WRITE ${BAD}/all_degenerate.obj "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\nf 1 1 2\n")
# The bunny cut off in the middle of its vertices (Assimp alone would abort the process).
file(READ ${PROJECT_SOURCE_DIR}/scenes/bunny/bun_zipper.ply BUNNY_HEAD LIMIT 50000)
file(WRITE ${BAD}/truncated_bunny.ply "${BUNNY_HEAD}")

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
zrak_cli_failure("trace: no such device" "--device 'no-such-device-xyz': no device name contains 'no-such-device-xyz'; found:"
  ${ZRAK_BIN} trace --mesh ${BAD}/one_triangle.obj --rays ${BAD}/no_rays.bin --out ${BAD}/hits.bin --device no-such-device-xyz)
zrak_cli_failure("trace: device index out of range" "--device '99': no device with index 99; found:"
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

# Bad rays: made by a setup test (CMake cannot write binary files).
add_test(NAME "cli: make bad rays" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_bad_rays.sh ${BAD}/rays)
set_tests_properties("cli: make bad rays" PROPERTIES FIXTURES_SETUP bad_rays)
foreach(case "nan_direction;dz is nan" "negative_tmin;tmin is -100.*expected tmin >= 0" "minus_inf_tmax;tmax is -inf")
  list(GET case 0 file)
  list(GET case 1 regex)
  zrak_cli_failure("trace: ${file}" "${file}\\.bin: ray 0: ${regex}"
    ${ZRAK_BIN} trace --mesh ${BAD}/one_triangle.obj --rays ${BAD}/rays/${file}.bin --out ${BAD}/hits.bin)
  set_tests_properties("cli: trace: ${file}" PROPERTIES FIXTURES_REQUIRED bad_rays)
endforeach()

zrak_cli_failure("render: a truncated PLY" "truncated_bunny\\.ply: truncated: element 'vertex' [0-9]+ of 35947"
  ${ZRAK_BIN} render ${BAD}/truncated_bunny.ply -o ${BAD}/never.png --size 8)
zrak_cli_failure("render: only degenerate triangles" "all_degenerate\\.obj: all 2 triangles are degenerate"
  ${ZRAK_BIN} render ${BAD}/all_degenerate.obj -o ${BAD}/never.png --size 8)
zrak_cli_failure("render: a huge size" "--size '100000x100000' is not WxH with sides 1\\.\\.16384"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD}/never.png --size 100000x100000)
zrak_cli_failure("render: a size with junk after it" "--size '10x10junk' is not WxH"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD}/never.png --size 10x10junk)
zrak_cli_failure("render: output in a missing directory" "no/such/dir/x\\.png: cannot write: the directory .* does not exist"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD}/no/such/dir/x.png --size 8)
zrak_cli_failure("render: output is a directory" "is a directory; give a file name"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD} --size 8)

# A whole JSON scene through the CLI (its pixels are checked in tests/cl/preview_test.cpp).
add_test(NAME "cli: render a JSON scene" COMMAND ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/cornell_spheres.json
  -o ${CMAKE_CURRENT_BINARY_DIR}/cornell_spheres.png --size 64x64)
set_tests_properties("cli: render a JSON scene" PROPERTIES
  ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache"
  PASS_REGULAR_EXPRESSION "cornell_spheres.png, 64x64, 1 spp.*rays: 4096 camera, [0-9]+ reflected/refracted")
add_test(NAME "cli: render --preview" COMMAND ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/cornell_spheres.json
  -o ${CMAKE_CURRENT_BINARY_DIR}/cornell_preview.png --size 64x64 --preview)
set_tests_properties("cli: render --preview" PROPERTIES
  ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache"
  PASS_REGULAR_EXPRESSION "--preview: .*64x64, [0-9]+ of 4096 rays hit")
add_test(NAME "cli: render the showcase" COMMAND ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/showcase/showcase.json
  -o ${CMAKE_CURRENT_BINARY_DIR}/showcase.png --size 48x48 --spp 1 --area-samples 2)
set_tests_properties("cli: render the showcase" PROPERTIES
  ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache"
  PASS_REGULAR_EXPRESSION "showcase.png, 48x48, 1 spp.*rays: 2304 camera, [0-9]+ reflected/refracted")

# A scene larger than the device may hold (ZRAK_DEVICE_MEMORY stands in for a small device):
# the scene file and the limit, never a crash or a black image.
zrak_cli_failure("render: a scene larger than the device's allocation limit"
  "bun_zipper\\.ply: the scene does not fit the device: a device buffer of [0-9]+ bytes exceeds the device's maximum allocation of 65536 bytes"
  ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/bunny/bun_zipper.ply -o ${BAD}/never.png --size 8)
set_tests_properties("cli: render: a scene larger than the device's allocation limit" PROPERTIES
  ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache;ZRAK_DEVICE_MEMORY=64K")
zrak_cli_failure("render: a bad ZRAK_DEVICE_MEMORY" "ZRAK_DEVICE_MEMORY='lots': expected a number of bytes, optionally with K, M or G"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD}/never.png --size 8)
set_tests_properties("cli: render: a bad ZRAK_DEVICE_MEMORY" PROPERTIES ENVIRONMENT "ZRAK_DEVICE_MEMORY=lots")
# --depth and --glossy-samples reach the renderer: depth 0 traces no secondary ray.
add_test(NAME "cli: render --depth 0" COMMAND ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/cornell_spheres.json
  -o ${CMAKE_CURRENT_BINARY_DIR}/cornell_depth0.png --size 32x32 --depth 0 --glossy-samples 3)
set_tests_properties("cli: render --depth 0" PROPERTIES
  ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache"
  PASS_REGULAR_EXPRESSION "rays: 1024 camera, 0 reflected/refracted \\(to depth 0\\)")

# Animated scenes: BART's two scenes frame by frame, a character's frames, one frame at a time.
function(zrak_cli_run name regex)
  add_test(NAME "cli: ${name}" COMMAND ${ARGN})
  set_tests_properties("cli: ${name}" PROPERTIES
    ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache" PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
zrak_cli_run("bart: Robots, two frames" "160 instances.*2 frames in .*update: animation"
  ${ZRAK_BIN} bart ${PROJECT_SOURCE_DIR}/scenes/bart/robots/aff/Robot.aff --frames 10:11 --size 24x24
  --csv ${CMAKE_CURRENT_BINARY_DIR}/robots.csv)
zrak_cli_run("bart: Kitchen, a frame and a flat rebuild" "1 frames in .*one flat kd-tree rebuilt instead"
  ${ZRAK_BIN} bart ${PROJECT_SOURCE_DIR}/scenes/bart/kitchen/aff/kitchen.aff --frames 400 --size 24x24 --rebuild
  --out ${CMAKE_CURRENT_BINARY_DIR}/kitchen-frames)
zrak_cli_run("render --frames: a glTF character" "frames 0:2 of [0-9]+.*3 frames in"
  ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/characters/robot-expressive/RobotExpressive.glb
  --frames 0:2 -o ${CMAKE_CURRENT_BINARY_DIR}/robot-frames/f_%02d.png --size 24x24)
zrak_cli_run("render --time: the MilkShape dwarf" "at 0\\.500 s .*update [0-9.]+ ms, render"
  ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/characters/dwarf/dwarf1.ms3d --time 0.5
  -o ${CMAKE_CURRENT_BINARY_DIR}/dwarf.png --size 24x24)
zrak_cli_failure("render --frames: no %d in the output" "a sequence needs a file name with one %d"
  ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/characters/dwarf/dwarf1.ms3d --frames 0:1 -o ${BAD}/x.png --size 8)
zrak_cli_failure("render --frames: past the last frame" "--frames '0:99999': .* has frames 0:[0-9]+"
  ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/characters/dwarf/dwarf1.ms3d --frames 0:99999 -o ${BAD}/f%d.png --size 8)
zrak_cli_failure("render --frames: a static scene" "nothing in it moves"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj --frames 0:1 -o ${BAD}/f%d.png --size 8)
zrak_cli_failure("bart: not an AFF file" "zrak bart reads BART's AFF scenes"
  ${ZRAK_BIN} bart ${BAD}/one_triangle.obj --frames 0 --size 8)
file(WRITE ${BAD}/truncated.aff "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 ")
zrak_cli_failure("bart: a truncated AFF file" "truncated\\.aff:[0-9]+: "
  ${ZRAK_BIN} bart ${BAD}/truncated.aff --size 8)
include(${CMAKE_CURRENT_SOURCE_DIR}/demos.cmake)
# A 3DS file's keyframer tracks (Assimp exposes them as an animation): its frames move.
zrak_cli_run("render --frames: a keyframed 3DS file" "frames 0:2 of [0-9]+.*3 frames in"
  ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/tests/data/3ds/RotatingCube.3DS
  --frames 0:2 -o ${CMAKE_CURRENT_BINARY_DIR}/cube-frames/f_%02d.png --size 24x24)

# What the verbs print and write, opened and parsed (tests/cli/lib.sh; each script says what
# it checks): devices, bench's three modes, bart's --csv and --out, render --frames' files.
function(zrak_cli_script name script)
  add_test(NAME "cli: ${name}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties("cli: ${name}" PROPERTIES ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache")
endfunction()
zrak_cli_script("devices: every device as the README lists it" devices_test.sh ${ZRAK_BIN})
if(TARGET zrak_embree)
  set(ZRAK_BENCH_EMBREE embree)
else()
  set(ZRAK_BENCH_EMBREE no-embree)
endif()
zrak_cli_script("bench --mesh: the table and the agreement with Embree" bench_mesh_test.sh
  ${ZRAK_BIN} ${PROJECT_SOURCE_DIR}/tests/data/teapot/teapot.obj 128 ${ZRAK_BENCH_EMBREE})
zrak_cli_script("bench --scene: per configuration and size, the stage table" bench_scene_test.sh
  ${ZRAK_BIN} ${PROJECT_SOURCE_DIR}/scenes/cornell_spheres.json 16,24 2)
zrak_cli_script("bart: the --csv rows and the --out frames" bart_outputs_test.sh
  ${ZRAK_BIN} ${PROJECT_SOURCE_DIR}/scenes/bart/robots/aff/Robot.aff ${CMAKE_CURRENT_BINARY_DIR}/bart-outputs)
zrak_cli_script("render --frames: the frame files" render_frames_test.sh
  ${ZRAK_BIN} ${PROJECT_SOURCE_DIR}/scenes/characters/dwarf/dwarf1.ms3d ${CMAKE_CURRENT_BINARY_DIR}/render-frames)
zrak_cli_script("render: a crash, abort, hang or blow-up of the model importer is one error" importer_faults_test.sh
  ${ZRAK_BIN} ${CMAKE_CURRENT_BINARY_DIR}/importer-faults)
# bench --demos always measures 512² with the area light and with 4x AA (14 cases, ~30 s on
# 2 cores, whatever --sizes says): only when asked for.
option(ZRAK_SLOW_CLI_TESTS "Also run the slow CLI tests (zrak bench --demos, ~30 s)" OFF)
if(ZRAK_SLOW_CLI_TESTS)
  zrak_cli_script("bench --demos: demos_fps.csv, the chart and the table" bench_demos_test.sh
    ${ZRAK_BIN} ${CMAKE_CURRENT_BINARY_DIR}/bench-demos driving 32)
endif()

# zrak compare on PFM renders (tools/zrak/compare.cpp): no OpenImageIO, exact differences.
zrak_cli_script("compare: the largest difference, the pixels differing, size and read errors" compare_test.sh
  ${ZRAK_BIN} ${PROJECT_SOURCE_DIR}/scenes/cornell_spheres.json ${CMAKE_CURRENT_BINARY_DIR}/compare)
zrak_cli_script("render --shadows: filtered by default, opaque darker, a bad value one error" shadows_test.sh
  ${ZRAK_BIN} ${PROJECT_SOURCE_DIR}/scenes/glass_shadow/glass_shadow.json ${CMAKE_CURRENT_BINARY_DIR}/shadows)
# tools/gpu-check.sh (issue 12): a bundle of this build, run on PoCL in its quick mode (~20 s on
# 2 cores, most of it gzip packing and unpacking the ~100 MiB payload).
zrak_cli_script("gpu-check: the bundle fits 60 MiB, runs every step on PoCL, lists devices from a clean directory"
  gpu_check_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gpu-check)

# The layer order the build enforces (tools/check_layers.cmake) refuses what it should.
add_test(NAME "cli: layers: an upward include and an include cycle fail the check"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.sh ${PROJECT_SOURCE_DIR})

add_test(NAME "cli: startup: OpenImageIO only when a format needs it" COMMAND bash
  ${CMAKE_CURRENT_SOURCE_DIR}/startup_libraries_test.sh ${ZRAK_BIN} ${CMAKE_CURRENT_BINARY_DIR}/startup)
set_tests_properties("cli: startup: OpenImageIO only when a format needs it" PROPERTIES
  ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache")

# Untrusted input (issue 11): each reproducer gives one message and exit 1, never a crash.
set(HOSTILE ${PROJECT_SOURCE_DIR}/tests/data/hostile)
file(WRITE ${BAD}/huge_coordinate.obj "v 0 0 0\nv 1 0 0\nv 2e38 -2e38 1\nv 0 1 0\nf 1 2 4\nf 1 2 3\n")
zrak_cli_failure("render: a vertex beyond ±1e18" "huge_coordinate\\.obj: vertex [0-9]+ \\(0-based\\) has a coordinate beyond ±1e18"
  ${ZRAK_BIN} render ${BAD}/huge_coordinate.obj -o ${BAD}/x.png --size 8)
foreach(t nan inf -inf)
  zrak_cli_failure("render --time ${t}" "--time: must be a finite number, not '${t}'"
    ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/characters/dwarf/dwarf1.ms3d --time ${t} -o ${BAD}/x.png --size 8)
endforeach()
zrak_cli_run("render X.aff without --time: its frame at 0 s" "Robot\\.aff at 0\\.000 s"
  ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/bart/robots/aff/Robot.aff -o ${CMAKE_CURRENT_BINARY_DIR}/robot0.png
  --size 16)
file(WRITE ${BAD}/billion_frames.aff "v\nfrom 0 0 -5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 0.1\nresolution 8 8\n"
  "l 0 5 -5\na 0 10 1000000000\nf 1 1 1 1 0 0 0 0\ns 0 0 0 1\n")
zrak_cli_failure("bart: a billion frames needs a range" "billion_frames\\.aff has 1000000000 frames, more than 'all' renders"
  ${ZRAK_BIN} bart ${BAD}/billion_frames.aff --size 8)
zrak_cli_failure("render --frames: a frame number past int" "--frames '0:99999999999': expected all, A:B or N"
  ${ZRAK_BIN} render ${BAD}/billion_frames.aff --frames 0:99999999999 -o ${BAD}/f%d.png --size 8)
zrak_cli_failure("trace: rays from /dev/zero" "/dev/zero: ray 0: direction is \\(0, 0, 0\\)"
  ${ZRAK_BIN} trace --mesh ${BAD}/one_triangle.obj --rays /dev/zero --out ${BAD}/hits.bin)
file(WRITE ${BAD}/huge_texture.json "{ \"materials\": { \"t\": { \"color\": { \"texture\": \"${HOSTILE}/huge_header.png\" } } },\n"
  "  \"objects\": [ { \"mesh\": \"one_triangle.obj\", \"material\": \"t\" } ] }\n")
zrak_cli_failure("render: a PNG that claims 15000x15000" "huge_header\\.png: the image claims 15000x15000 pixels: more than zrak reads"
  ${ZRAK_BIN} render ${BAD}/huge_texture.json -o ${BAD}/x.png --size 8)
file(WRITE ${BAD}/truncated_texture.json "{ \"materials\": { \"t\": { \"color\": { \"texture\": \"${HOSTILE}/truncated_pixels.png\" } } },\n"
  "  \"objects\": [ { \"mesh\": \"one_triangle.obj\", \"material\": \"t\" } ] }\n")
add_test(NAME "cli: render: a model's missing and unreadable textures warn, --strict and a strict scene make them errors"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/model_textures_test.sh ${ZRAK_BIN} ${HOSTILE} ${CMAKE_CURRENT_BINARY_DIR}/model-textures)
set_tests_properties("cli: render: a model's missing and unreadable textures warn, --strict and a strict scene make them errors"
  PROPERTIES ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache")
add_test(NAME "cli: render: a truncated PNG texture, one line of error" COMMAND bash
  ${CMAKE_CURRENT_SOURCE_DIR}/expect_one_line.sh "truncated_pixels\\.png: "
  ${ZRAK_BIN} render ${BAD}/truncated_texture.json -o ${BAD}/x.png --size 8)
file(WRITE ${BAD}/url_buffer.gltf "{ \"asset\": { \"version\": \"2.0\" }, \"buffers\": [ { \"uri\": \"https://example.com/mesh.bin\", \"byteLength\": 36 } ],\n"
  "  \"bufferViews\": [ { \"buffer\": 0, \"byteLength\": 36 } ],\n"
  "  \"accessors\": [ { \"bufferView\": 0, \"componentType\": 5126, \"count\": 3, \"type\": \"VEC3\", \"min\": [0,0,0], \"max\": [1,1,0] } ],\n"
  "  \"meshes\": [ { \"primitives\": [ { \"attributes\": { \"POSITION\": 0 } } ] } ], \"nodes\": [ { \"mesh\": 0 } ],\n"
  "  \"scenes\": [ { \"nodes\": [0] } ], \"scene\": 0 }\n")
zrak_cli_failure("render: a glTF buffer at a URL" "url_buffer\\.gltf: buffer 0's uri 'https://example\\.com/mesh\\.bin' is a URL \\(https:\\)"
  ${ZRAK_BIN} render ${BAD}/url_buffer.gltf -o ${BAD}/x.png --size 8)
# --root: a scene's includes may not leave it; without --root the error quotes at most 40
# characters of what it read.
file(MAKE_DIRECTORY ${BAD}/rooted)
file(WRITE ${BAD}/rooted/escape.aff "v\nfrom 0 0 -5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 0.1\nresolution 8 8\n"
  "i 0 ../../../../../../../../../../../../etc/passwd\n")
zrak_cli_failure("render --root: an include outside the root" "etc/passwd: is outside the directory scenes may read from \\(--root"
  ${ZRAK_BIN} render ${BAD}/rooted/escape.aff --root ${BAD}/rooted -o ${BAD}/x.png --size 8)
file(WRITE ${BAD}/long_line.aff "v\nfrom 0 0 -5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 0.1\nresolution 8 8\n"
  "root:x:0:0:root:/root:/bin/bash-and-then-a-great-deal-more-text-that-must-not-be-quoted\n")
zrak_cli_failure("render: an unknown AFF command is quoted short" "unknown command 'root:x:0:0:root:/root:/bin/bash-and-then…' ?$"
  ${ZRAK_BIN} render ${BAD}/long_line.aff -o ${BAD}/x.png --size 8)
zrak_cli_script("render -o: symbolic links written through, devices in place" output_files_test.sh
  ${ZRAK_BIN} ${PROJECT_SOURCE_DIR}/scenes/cornell_spheres.json ${CMAKE_CURRENT_BINARY_DIR}/output-files)
file(WRITE ${BAD}/outside.mtl "newmtl red\nKd 1 0 0\n")
file(WRITE ${BAD}/rooted/mtl_outside.obj "mtllib ../outside.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
zrak_cli_failure("render --root: an OBJ's MTL file outside the root" "mtl_outside\\.obj: .*outside\\.mtl, which is outside the directory scenes may read from \\(--root"
  ${ZRAK_BIN} render ${BAD}/rooted/mtl_outside.obj --root ${BAD}/rooted -o ${BAD}/x.png --size 8)
zrak_cli_run("render without --root: the same OBJ reads its MTL" "zrak render: .*mtl_outside\\.obj"
  ${ZRAK_BIN} render ${BAD}/rooted/mtl_outside.obj -o ${BAD}/x.png --size 8)

# Any OpenCL device (issue 12): every kernel on Oclgrind, the strict simulated device, at the
# GPU path's packet width 1 and the CPU packets' 16; any report of Oclgrind's fails the test
# (oclgrind_test.sh). Small on purpose: Oclgrind runs ~10⁵ times slower than PoCL.
find_file(OCLGRIND_ICD liboclgrind-rt-icd.so PATHS /usr/lib/oclgrind /usr/lib/x86_64-linux-gnu/oclgrind
  NO_DEFAULT_PATH)
if(NOT OCLGRIND_ICD)
  set(OCLGRIND_ICD /usr/lib/oclgrind/liboclgrind-rt-icd.so)  # the test then says it is missing
endif()
set(OCLGRIND_DIR ${CMAKE_CURRENT_BINARY_DIR}/oclgrind)
function(zrak_oclgrind name width kind)
  add_test(NAME "oclgrind: ${name}, width ${width}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/oclgrind_test.sh
    ${ZRAK_BIN} ${OCLGRIND_ICD} "${OCLGRIND_DIR}/${name}-${width}" ${width} ${kind} ${ARGN})
  set_tests_properties("oclgrind: ${name}, width ${width}" PROPERTIES LABELS oclgrind
    ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache")
endfunction()
foreach(width 1 16)
  # Point, rectangle, sphere and disk lights; mirror, glossy, glass with absorption; textured
  # colour and reflection; a sub-scene placed twice, once with a material override.
  zrak_oclgrind("every light and material" ${width} image
    render ${PROJECT_SOURCE_DIR}/tests/data/oclgrind/features.json --size 8x8 -o @OUT@)
  # A skinned character's frame (MS3D, its textures), rigid parts. (Smooth skins and other
  # deforming sub-scenes draw an uninitialised-value report here that is not explained yet:
  # see README, "Geometry whose vertices move".)
  zrak_oclgrind("a character frame" ${width} image
    render ${PROJECT_SOURCE_DIR}/scenes/characters/dwarf/dwarf1.ms3d --time 0.5 --size 6x6 -o @OUT@ --skinning rigid)
  zrak_oclgrind("trace closest" ${width} hits
    trace --mesh ${PROJECT_SOURCE_DIR}/tests/data/obj-edgecases/cube.obj --rays @RAYS@ --out @OUT@)
  zrak_oclgrind("trace any" ${width} hits
    trace --mesh ${PROJECT_SOURCE_DIR}/tests/data/obj-edgecases/cube.obj --rays @RAYS@ --out @OUT@ --any)
endforeach()
add_test(NAME "oclgrind: a planted uninitialised read fails the check" COMMAND bash
  ${CMAKE_CURRENT_SOURCE_DIR}/oclgrind_planted_test.sh ${ZRAK_BIN} ${OCLGRIND_ICD} ${OCLGRIND_DIR}/planted)
set_tests_properties("oclgrind: a planted uninitialised read fails the check" PROPERTIES LABELS oclgrind
  ENVIRONMENT "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache")

# One frame on two devices (issue 12; docs/architecture.md, "Several devices"): PoCL lists one
# CPU device per word of POCL_DEVICES. The images equal the one-device images; a bad list is
# one message; what takes one device says so.
set(ZRAK_TWO_DEVICES_ENV "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache;POCL_DEVICES=pthread pthread")
add_test(NAME "cli: render --device 0,1: the one-device images, shares printed" COMMAND bash
  ${CMAKE_CURRENT_SOURCE_DIR}/multi_device_test.sh ${ZRAK_BIN} $<TARGET_FILE:zrak-terrain>
  ${PROJECT_SOURCE_DIR}/scenes/showcase/showcase.json ${PROJECT_SOURCE_DIR}/scenes/characters/dwarf/dwarf1.ms3d
  ${CMAKE_CURRENT_BINARY_DIR}/multi-device)
set_tests_properties("cli: render --device 0,1: the one-device images, shares printed" PROPERTIES
  ENVIRONMENT "${ZRAK_TWO_DEVICES_ENV}")
zrak_cli_failure("render --device 0,7: no device 7" "--device '0,7': no device with index 7; found:"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD}/x.png --size 8 --device 0,7)
zrak_cli_failure("render --device 0,0: a device named twice" "--device '0,0': device 0 \\(.*\\) is named twice; found:"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD}/x.png --size 8 --device 0,0)
zrak_cli_failure("render --device 0,: an empty item" "--device '0,': an empty item in the list"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD}/x.png --size 8 --device 0,)
zrak_cli_failure("trace --device 0,1: one device" "--device '0,1': this runs on one device"
  ${ZRAK_BIN} trace --mesh ${BAD}/one_triangle.obj --rays ${BAD}/no_rays.bin --out ${BAD}/hits.bin --device 0,1)
zrak_cli_failure("bench --mesh --device all: one device" "--device 'all': this runs on one device"
  ${ZRAK_BIN} bench --mesh ${BAD}/one_triangle.obj --size 8 --device all)
zrak_cli_failure("render --preview --device 0,1: one device" "--preview runs on one device"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD}/x.png --size 8 --preview --device 0,1)
zrak_cli_failure("ZRAK_DEVICE=0,0: a device named twice" "ZRAK_DEVICE '0,0': device 0 \\(.*\\) is named twice"
  ${ZRAK_BIN} render ${BAD}/one_triangle.obj -o ${BAD}/x.png --size 8)
foreach(name "render --device 0,7: no device 7" "render --device 0,0: a device named twice"
    "render --device 0,: an empty item" "trace --device 0,1: one device" "bench --mesh --device all: one device"
    "render --preview --device 0,1: one device")
  set_tests_properties("cli: ${name}" PROPERTIES ENVIRONMENT "${ZRAK_TWO_DEVICES_ENV}")
endforeach()
set_tests_properties("cli: ZRAK_DEVICE=0,0: a device named twice" PROPERTIES
  ENVIRONMENT "${ZRAK_TWO_DEVICES_ENV};ZRAK_DEVICE=0,0")
zrak_cli_script("bench --scene --device 0,1: the stage table and the tiles per device" bench_scene_test.sh
  ${ZRAK_BIN} ${PROJECT_SOURCE_DIR}/scenes/cornell_spheres.json 16,24 2 0,1)
set_tests_properties("cli: bench --scene --device 0,1: the stage table and the tiles per device" PROPERTIES
  ENVIRONMENT "${ZRAK_TWO_DEVICES_ENV}")

# Issue 14: .zsum slices, zrak merge, tools/zrak_farm.py on Dask.
include(${CMAKE_CURRENT_SOURCE_DIR}/farm.cmake)
