# zrak_demos: the three interactive demos' scenes (demos/common/demo.h), no window: the app,
# headless runs, `zrak bench --demos` and the tests drive them the same way.
add_library(zrak_demos STATIC
  procedural.cpp
  demo_terrain.cpp
  demo_driving.cpp
  demo_robot.cpp
  demo_registry.cpp
)
target_include_directories(zrak_demos PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zrak_demos PUBLIC zrak_animated zrak_accel)
target_compile_definitions(zrak_demos PRIVATE ZRAK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
