# One Google Benchmark executable per bench/bench_*.cpp. Run them from the build tree, e.g.
#   ./build/bench/bench_algorithms --benchmark_min_time=0.2
file(GLOB SPACEDYN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${SPACEDYN_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE spacedyn::spacedyn benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE SPACEDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# bench_rt times the loop core of `spacedyn rt` (apps/rt_loop.cpp)
if(TARGET bench_rt)
  target_link_libraries(bench_rt PRIVATE spacedyn_cli)
endif()
