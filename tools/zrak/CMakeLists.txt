add_executable(zrak main.cpp devices.cpp trace.cpp render.cpp animate.cpp bart.cpp frames.cpp bench.cpp bench_scene.cpp
  bench_demos.cpp)
target_link_libraries(zrak PRIVATE zrak_demos)
target_link_libraries(zrak PRIVATE zrak_render zrak_animated CLI11::CLI11)
if(TARGET zrak_embree)
  target_link_libraries(zrak PRIVATE zrak_embree)
endif()
