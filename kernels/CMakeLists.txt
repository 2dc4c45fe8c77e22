# Embeds the kernels into the host at build time (host/cl/kernel_source.h says how).
add_executable(zrak_embed
  ${PROJECT_SOURCE_DIR}/tools/cmake/embed_kernels.cpp
  ${PROJECT_SOURCE_DIR}/host/cl/kernel_source.cpp)
target_include_directories(zrak_embed PRIVATE ${PROJECT_SOURCE_DIR})

file(GLOB_RECURSE ZRAK_KERNEL_FILES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cl ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/zrak_kernels_embedded.cpp)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND zrak_embed ${CMAKE_CURRENT_SOURCE_DIR} zrak.cl ${embedded}
  DEPENDS zrak_embed ${ZRAK_KERNEL_FILES}
  COMMENT "Embedding OpenCL kernels"
  VERBATIM)
set(ZRAK_EMBEDDED_KERNELS_CPP ${embedded} PARENT_SCOPE)
# The rule lives in this directory; host/'s zrak_cl depends on this target to run it first.
add_custom_target(zrak_kernels DEPENDS ${embedded})
