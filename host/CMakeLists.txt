# One static library per folder, each linking only the layers below it (docs/architecture.md,
# "Layers"). From the bottom:
#
#   core      math, errors, logging, files, images
#   scene     what a scene is and the loaders of its files (models, JSON, the OBJ convention)
#   anim      clips, skeletons, splines, characters
#   animated  animated scenes (BART's AFF, characters placed in a scene) over scene + anim
#   accel     the kd-tree, Wald's triangles, the top-level BVH, host traversal, ray sets
#   device    host data → the records the kernels read
#   cl        OpenCL: devices, programs, buffers, the embedded kernels
#   render    ray queries on a device and the Whitted renderer
#
# Every target's include root is the repository, so tools/check_layers.cmake (run on every
# build, target zrak_layers) is what fails an include of a layer above.

add_library(zrak_core STATIC
  core/log.cpp
  core/file_io.cpp
  core/image_io.cpp
)
target_include_directories(zrak_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zrak_core PUBLIC glm::glm Threads::Threads PRIVATE PNG::PNG ${CMAKE_DL_LIBS})
# OpenImageIO as a module image_io.cpp loads on first use (core/oiio_module.cpp says why):
# linked into the programs, its 260 libraries cost every process 0.4 s of dynamic loading.
add_library(zrak_oiio MODULE core/oiio_module.cpp)
target_include_directories(zrak_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(zrak_oiio PRIVATE PkgConfig::OIIO)
add_dependencies(zrak_core zrak_oiio)
target_compile_definitions(zrak_core PRIVATE ZRAK_OIIO_MODULE_PATH="$<TARGET_FILE:zrak_oiio>")

add_library(zrak_scene STATIC
  scene/mesh.cpp
  scene/import_process.cpp
  scene/ply_reader.cpp
  scene/model.cpp
  scene/texture.cpp
  scene/obj_convention.cpp
  scene/json_document.cpp
  scene/scene_json.cpp
  scene/scene.cpp
  scene/default_view.cpp
  scene/scene_file.cpp
  scene/gltf_check.cpp
  scene/scene_geometry.cpp
  scene/material.cpp
)
target_link_libraries(zrak_scene PUBLIC zrak_core assimp::assimp nlohmann_json::nlohmann_json)
# Assimp reads models in a process of its own, tools/zrak-import (scene/import_process.h): built
# with the library, so that whatever reads models has it; the build tree's path is the last place
# import_process.cpp looks.
add_dependencies(zrak_scene zrak-import)
set_source_files_properties(scene/import_process.cpp PROPERTIES
  COMPILE_DEFINITIONS "ZRAK_IMPORTER_PATH=\"$<TARGET_FILE:zrak-import>\"")

add_library(zrak_anim STATIC
  anim/animation.cpp
  anim/character_import.cpp
  anim/gltf_channels.cpp
  anim/kochanek_bartels.cpp
)
target_link_libraries(zrak_anim PUBLIC zrak_scene)

add_library(zrak_animated STATIC
  animated/aff.cpp
  animated/animated_scene.cpp
)
target_link_libraries(zrak_animated PUBLIC zrak_anim zrak_scene)

add_library(zrak_accel STATIC
  accel/triangle_wald.cpp
  accel/primitive.cpp
  accel/kdtree_builder.cpp
  accel/kdtree_stats.cpp
  accel/clip_triangle.cpp
  accel/kdtree_traverse.cpp
  accel/instances.cpp
  accel/ray_sets.cpp
)
target_link_libraries(zrak_accel PUBLIC zrak_scene)

# zrak_embree: Embree 3 as a reference, only for tests and benchmarks (an accel-level library).
if(embree_FOUND)
  add_library(zrak_embree STATIC accel/embree_reference.cpp)
  target_link_libraries(zrak_embree PUBLIC zrak_accel embree)
  target_compile_definitions(zrak_embree PUBLIC ZRAK_HAVE_EMBREE=1)
endif()

add_library(zrak_device STATIC
  device/flatten.cpp
  device/layout_check.cpp
)
target_link_libraries(zrak_device PUBLIC zrak_accel zrak_scene)

add_library(zrak_cl STATIC
  cl/error.cpp
  cl/context.cpp
  cl/program.cpp
  cl/kernel_source.cpp
  ${ZRAK_EMBEDDED_KERNELS_CPP}
)
target_link_libraries(zrak_cl PUBLIC zrak_core OpenCL::OpenCL)
add_dependencies(zrak_cl zrak_kernels)

add_library(zrak_render STATIC
  render/ray_tracer.cpp
  render/preview.cpp
  render/renderer.cpp
)
target_link_libraries(zrak_render PUBLIC zrak_cl zrak_device zrak_accel zrak_scene)

# The layer order, checked on every build: an include of a layer above, or an include cycle,
# fails the build with the file and line (tools/check_layers.cmake).
file(GLOB_RECURSE ZRAK_HOST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp
  COMMAND ${CMAKE_COMMAND} -D ZRAK_ROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/tools/check_layers.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp
  DEPENDS ${ZRAK_HOST_FILES} ${PROJECT_SOURCE_DIR}/tools/check_layers.cmake
  COMMENT "Checking the host's layer order and include cycles"
  VERBATIM)
add_custom_target(zrak_layers ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp)
add_dependencies(zrak_core zrak_layers)
