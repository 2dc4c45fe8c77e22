# The demo programs as a user runs them (include()d from tests/cli/CMakeLists.txt): each in
# a real window under Xvfb (Mesa's software OpenGL), headless, and without a display.
# tests/cli/demo_window_test.sh says what each checks.
set(ZRAK_DEMO_TEST_SH ${CMAKE_CURRENT_LIST_DIR}/demo_window_test.sh)
set(ZRAK_DEMO_TEST_ENV "ZRAK_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache")
foreach(demo terrain driving robot)
  add_test(NAME "demo: ${demo}: window, 60 frames, light type changes the frame"
    COMMAND bash ${ZRAK_DEMO_TEST_SH} window $<TARGET_FILE:zrak-${demo}> ${CMAKE_CURRENT_BINARY_DIR}/demo-${demo}-window)
  add_test(NAME "demo: ${demo}: headless, 30 frames"
    COMMAND bash ${ZRAK_DEMO_TEST_SH} headless $<TARGET_FILE:zrak-${demo}> ${CMAKE_CURRENT_BINARY_DIR}/demo-${demo}-headless)
  add_test(NAME "demo: ${demo}: headless progressive refinement, 8 still frames = 8 samples"
    COMMAND bash ${ZRAK_DEMO_TEST_SH} progressive $<TARGET_FILE:zrak-${demo}> ${CMAKE_CURRENT_BINARY_DIR}/demo-${demo}-progressive)
  set_tests_properties("demo: ${demo}: window, 60 frames, light type changes the frame"
    "demo: ${demo}: headless, 30 frames" "demo: ${demo}: headless progressive refinement, 8 still frames = 8 samples"
    PROPERTIES ENVIRONMENT "${ZRAK_DEMO_TEST_ENV}" PASS_REGULAR_EXPRESSION "PASS")
endforeach()
# The OpenGL 2.1 path (a compatibility context, ImGui's OpenGL2 backend).
add_test(NAME "demo: terrain: window on OpenGL 2.1"
  COMMAND bash ${ZRAK_DEMO_TEST_SH} window $<TARGET_FILE:zrak-terrain> ${CMAKE_CURRENT_BINARY_DIR}/demo-terrain-gl21 --gl 2.1)
add_test(NAME "demo: terrain: no display is one message, no crash"
  COMMAND bash ${ZRAK_DEMO_TEST_SH} nodisplay $<TARGET_FILE:zrak-terrain> ${CMAKE_CURRENT_BINARY_DIR}/demo-nodisplay)
set_tests_properties("demo: terrain: window on OpenGL 2.1" "demo: terrain: no display is one message, no crash"
  PROPERTIES ENVIRONMENT "${ZRAK_DEMO_TEST_ENV}" PASS_REGULAR_EXPRESSION "PASS")
# Each window test starts its own X server (xvfb-run -a picks a free display); serialised
# anyway so the 2 cores render one demo at a time.
set_tests_properties("demo: terrain: window, 60 frames, light type changes the frame"
  "demo: driving: window, 60 frames, light type changes the frame"
  "demo: robot: window, 60 frames, light type changes the frame" "demo: terrain: window on OpenGL 2.1"
  PROPERTIES RESOURCE_LOCK zrak_demo_window)
