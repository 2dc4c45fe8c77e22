# Issue 14: a still's samples in .zsum slices (`zrak render --samples A:B --sums`, `zrak
# merge`; docs/zsum-format.md) and tools/zrak_farm.py on a local Dask cluster (127.0.0.1 only).
# Included from tests/cli/CMakeLists.txt (ZRAK_BIN, BAD, zrak_cli_script are set there).
set(ZSUM ${CMAKE_CURRENT_BINARY_DIR}/zsum)
set(ZRAK_TEST_CACHE "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache")
zrak_cli_script("merge: slices of a still are its one-process render bit for bit" merge_test.sh
  ${ZRAK_BIN} ${PROJECT_SOURCE_DIR}/scenes/cornell_spheres.json ${CMAKE_CURRENT_BINARY_DIR}/merge)

add_test(NAME "cli: merge: make slices" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_zsum_slices.sh ${ZRAK_BIN}
  ${PROJECT_SOURCE_DIR}/scenes/cornell_spheres.json ${PROJECT_SOURCE_DIR}/scenes/showcase/showcase.json ${ZSUM})
set_tests_properties("cli: merge: make slices" PROPERTIES FIXTURES_SETUP zsum_slices ENVIRONMENT "${ZRAK_TEST_CACHE}")
# Each refusal: one line on stderr, a non-zero exit, no image.
function(zrak_merge_refusal name regex)
  add_test(NAME "cli: merge: ${name}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_one_line.sh "${regex}"
    ${ZRAK_BIN} merge ${ARGN} -o ${ZSUM}/never.pfm)
  set_tests_properties("cli: merge: ${name}" PROPERTIES FIXTURES_REQUIRED zsum_slices)
endfunction()
zrak_merge_refusal("slices of different scenes" "other2_4\\.zsum and .*a0_2\\.zsum are of different scenes or settings \\(scene hash [0-9a-f]{16}, [0-9a-f]{16}\\)$"
  ${ZSUM}/a0_2.zsum ${ZSUM}/other2_4.zsum)
zrak_merge_refusal("slices of different sizes" "size2_4\\.zsum and .*a0_2\\.zsum are of different sizes \\(16x8, 16x16\\)"
  ${ZSUM}/a0_2.zsum ${ZSUM}/size2_4.zsum)
zrak_merge_refusal("slices of different seeds" "seed2_4\\.zsum and .*a0_2\\.zsum have different seeds \\(9, 0\\)$"
  ${ZSUM}/a0_2.zsum ${ZSUM}/seed2_4.zsum)
zrak_merge_refusal("slices of different sample counts" "spp8_2_4\\.zsum and .*a0_2\\.zsum are slices of renders of different sample counts \\(8, 4 samples per pixel\\)$"
  ${ZSUM}/a0_2.zsum ${ZSUM}/spp8_2_4.zsum)
zrak_merge_refusal("overlapping slices" "a0_2\\.zsum \\(samples 0:2\\) and .*a1_3\\.zsum \\(samples 1:3\\) overlap"
  ${ZSUM}/a1_3.zsum ${ZSUM}/a0_2.zsum ${ZSUM}/a3_4.zsum)
zrak_merge_refusal("the same slice twice" "a2_4\\.zsum \\(samples 2:4\\) and .*a2_4\\.zsum \\(samples 2:4\\) overlap"
  ${ZSUM}/a0_2.zsum ${ZSUM}/a2_4.zsum ${ZSUM}/a2_4.zsum)
zrak_merge_refusal("missing samples at the end" "samples 2:4 of 4 are in no slice \\(the last is .*a0_2\\.zsum \\(samples 0:2\\)\\)$"
  ${ZSUM}/a0_2.zsum)
zrak_merge_refusal("missing samples in the middle" "samples 2:3 of 4 are in no slice \\(the next is .*a3_4\\.zsum \\(samples 3:4\\)\\)$"
  ${ZSUM}/a3_4.zsum ${ZSUM}/a0_2.zsum)
zrak_merge_refusal("missing samples at the start" "samples 0:2 of 4 are in no slice \\(the next is .*a2_4\\.zsum"
  ${ZSUM}/a2_4.zsum)
zrak_merge_refusal("a truncated slice" "truncated\\.zsum: truncated: 1000 bytes, expected 6272 for 16x16 pixels$"
  ${ZSUM}/a0_2.zsum ${ZSUM}/truncated.zsum)
zrak_merge_refusal("a corrupt slice" "corrupt\\.zsum: corrupt: the pixel sums' hash is [0-9a-f]{16}, the header says [0-9a-f]{16}$"
  ${ZSUM}/a0_2.zsum ${ZSUM}/corrupt.zsum)
zrak_merge_refusal("not a slice" "one_triangle\\.obj: not a zrak pixel-sum file"
  ${BAD}/one_triangle.obj)
zrak_merge_refusal("no such file" "nope\\.zsum: cannot open file$"
  ${ZSUM}/nope.zsum)
foreach(case "5:3;--samples '5:3': expected A:B" "0:9;--samples '0:9': expected A:B, samples A up to B \\(excluded\\), 0 <= A < B <= 4"
             "2;--samples '2': expected A:B")
  list(GET case 0 spec)
  list(GET case 1 regex)
  add_test(NAME "cli: render --samples ${spec}: refused" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_one_line.sh
    "${regex}" ${ZRAK_BIN} render ${BAD}/one_triangle.obj --spp 4 --samples ${spec} --sums ${BAD}/never.zsum --size 8)
endforeach()
add_test(NAME "cli: render: neither -o nor --sums" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_one_line.sh
  "give -o OUT \\(an image\\), --sums FILE \\(a \\.zsum slice\\) or both" ${ZRAK_BIN} render ${BAD}/one_triangle.obj --size 8)
add_test(NAME "cli: render --sums with --frames: refused" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_one_line.sh
  "--sums writes one frame's pixel sums: not with --frames"
  ${ZRAK_BIN} render ${PROJECT_SOURCE_DIR}/scenes/characters/dwarf/dwarf1.ms3d --frames 0:1 --sums ${BAD}/never.zsum --size 8)
zrak_cli_run("frames: BART Kitchen's frame count" "800 frames, 0\\.000 … [0-9.]+ s, BART"
  ${ZRAK_BIN} frames ${PROJECT_SOURCE_DIR}/scenes/bart/kitchen/aff/kitchen.aff)

# tools/zrak_farm.py: Debian's Dask (python3-distributed) under Debian's Python, as
# tools/install-deps.sh installs it (a Python of its own on PATH may lack it).
set(ZRAK_FARM_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python with Dask's distributed, for zrak_farm.py's tests")
set(FARM ${CMAKE_CURRENT_BINARY_DIR}/farm)
set(KITCHEN ${PROJECT_SOURCE_DIR}/scenes/bart/kitchen/aff/kitchen.aff)
add_test(NAME "cli: farm: zrak bart's reference frames" COMMAND ${ZRAK_BIN} bart ${KITCHEN} --frames 0:11 --size 64x64
  --out ${FARM}/reference)
set_tests_properties("cli: farm: zrak bart's reference frames" PROPERTIES FIXTURES_SETUP farm_reference
  ENVIRONMENT "${ZRAK_TEST_CACHE}")
foreach(case "frames;12 frames of BART Kitchen on 2 workers are zrak bart's bit for bit"
             "kill;a worker killed mid-frame, every frame arrives once"
             "rerun;a rerun after completion does nothing"
             "still;a still in 4 slices is the one-process render bit for bit")
  list(GET case 0 mode)
  list(GET case 1 what)
  set(scene ${KITCHEN})
  if(mode STREQUAL "still")
    set(scene ${PROJECT_SOURCE_DIR}/scenes/cornell_spheres.json)
  endif()
  set(dir ${FARM}/${mode})
  if(mode STREQUAL "rerun")
    set(dir ${FARM}/frames)
  endif()
  add_test(NAME "cli: farm: ${what}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm_test.sh ${mode} ${ZRAK_FARM_PYTHON}
    ${PROJECT_SOURCE_DIR}/tools/zrak_farm.py ${ZRAK_BIN} ${scene} ${FARM}/reference ${dir})
  # Two worker processes, each running zrak on both cores: one at a time beside other tests.
  set_tests_properties("cli: farm: ${what}" PROPERTIES ENVIRONMENT "${ZRAK_TEST_CACHE}" RESOURCE_LOCK zrak_farm
    TIMEOUT 120)
  if(NOT mode STREQUAL "still")
    set_tests_properties("cli: farm: ${what}" PROPERTIES FIXTURES_REQUIRED farm_reference)
  endif()
endforeach()
set_tests_properties("cli: farm: 12 frames of BART Kitchen on 2 workers are zrak bart's bit for bit" PROPERTIES
  FIXTURES_SETUP farm_frames)
set_tests_properties("cli: farm: a rerun after completion does nothing" PROPERTIES FIXTURES_REQUIRED "farm_reference;farm_frames")
