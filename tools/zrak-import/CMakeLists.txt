# zrak-import, the model importer process (main.cpp; docs/architecture.md, "Importer
# isolation"): Assimp and nothing of zrak but host/scene/import_wire.h. Built beside zrak,
# where zrak looks for it after $ZRAK_IMPORTER; zrak_scene depends on it (host/CMakeLists.txt),
# so every program that reads models (zrak, the demos, the tests) has it built.
add_executable(zrak-import main.cpp)
target_include_directories(zrak-import PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(zrak-import PRIVATE assimp::assimp)
set_target_properties(zrak-import PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools/zrak)
