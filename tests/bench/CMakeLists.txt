# Google Benchmark programs (docs/performance.md). Run, e.g.:
#   build/release/bin/bench_render --benchmark_min_time=0.05
find_package(benchmark REQUIRED)

if(TARGET sim_camera_render)
  add_executable(bench_render bench_render.cpp)
  target_compile_definitions(bench_render PRIVATE ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_render PRIVATE sim_camera_render benchmark::benchmark)
endif()
