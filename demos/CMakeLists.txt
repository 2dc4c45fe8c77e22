# The demos' window app and its three programs. The scenes (library zrak_demos, make_demo())
# are demos/scenes, added before this directory by the top level.
find_package(glfw3 3.3 REQUIRED)
find_package(OpenGL REQUIRED)
# Debian's libimgui-dev: the core and the GLFW / OpenGL2 / OpenGL3 backends in one libimgui.a.
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
find_path(IMGUI_BACKENDS_DIR imgui_impl_glfw.h HINTS ${IMGUI_INCLUDE_DIR}/backends REQUIRED)
find_library(IMGUI_LIBRARY imgui REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)  # imgui.pc: Requires: stb (its font rasteriser and packer)
if(NOT TARGET zrak_imgui)
  add_library(zrak_imgui INTERFACE)
  target_include_directories(zrak_imgui SYSTEM INTERFACE ${IMGUI_INCLUDE_DIR} ${IMGUI_BACKENDS_DIR})
  target_link_libraries(zrak_imgui INTERFACE ${IMGUI_LIBRARY} ${STB_LIBRARY} ${CMAKE_DL_LIBS})
endif()

# Input mapping and scripts: pure (no window, no OpenCL); the host tests link this library
# (tests/host/demo/ tests the key mapping and the scripts).
add_library(zrak_demo_input STATIC common/input.cpp common/script.cpp)
target_link_libraries(zrak_demo_input PUBLIC zrak_core)

add_library(zrak_demo_app STATIC common/app.cpp common/options.cpp common/session.cpp common/headless.cpp
  common/window.cpp common/gl_window.cpp common/panel.cpp)
target_link_libraries(zrak_demo_app PUBLIC zrak_demo_input zrak_demos zrak_render glfw OpenGL::GL zrak_imgui CLI11::CLI11)

foreach(demo terrain driving robot)
  add_executable(zrak-${demo} ${demo}/main.cpp)
  target_link_libraries(zrak-${demo} PRIVATE zrak_demo_app)
endforeach()
