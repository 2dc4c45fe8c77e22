# zrak_core: everything on the host that needs no OpenCL (tests of it link no OpenCL).
add_library(zrak_core STATIC
  core/log.cpp
  core/file_io.cpp
  core/image_io.cpp
  scene/mesh.cpp
  scene/ply_check.cpp
  scene/model.cpp
  scene/texture.cpp
  scene/obj_convention.cpp
  scene/json_document.cpp
  scene/scene_json.cpp
  scene/scene.cpp
  scene/scene_file.cpp
  scene/animated_scene.cpp
  scene/scene_geometry.cpp
  scene/material.cpp
  scene/aff.cpp
  anim/animation.cpp
  anim/character_import.cpp
  anim/gltf_channels.cpp
  anim/kochanek_bartels.cpp
  accel/triangle_wald.cpp
  accel/primitive.cpp
  accel/kdtree_builder.cpp
  accel/kdtree_traverse.cpp
  accel/instances.cpp
  device/flatten.cpp
  device/layout_check.cpp
  render/ray_sets.cpp
)
target_include_directories(zrak_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zrak_core PUBLIC glm::glm assimp::assimp PkgConfig::OIIO Threads::Threads
  nlohmann_json::nlohmann_json)

# zrak_embree: Embree 3 as a reference, only for tests and benchmarks.
if(embree_FOUND)
  add_library(zrak_embree STATIC accel/embree_reference.cpp)
  target_link_libraries(zrak_embree PUBLIC zrak_core embree)
  target_compile_definitions(zrak_embree PUBLIC ZRAK_HAVE_EMBREE=1)
endif()

# zrak_cl: the OpenCL layer, the embedded kernels and the device-side ray queries.
add_library(zrak_cl STATIC
  cl/error.cpp
  cl/context.cpp
  cl/program.cpp
  cl/kernel_source.cpp
  render/ray_tracer.cpp
  render/preview.cpp
  render/renderer.cpp
  ${ZRAK_EMBEDDED_KERNELS_CPP}
)
target_link_libraries(zrak_cl PUBLIC zrak_core OpenCL::OpenCL)
add_dependencies(zrak_cl zrak_kernels)
