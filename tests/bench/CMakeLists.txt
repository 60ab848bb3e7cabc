find_package(benchmark REQUIRED)

# The vision pipeline: speed (bench_vision) and accuracy (vision_accuracy) on synthetic frames.
if(TARGET vision_synthetic)
  add_executable(bench_vision bench_vision.cpp)
  target_link_libraries(bench_vision PRIVATE vision_synthetic benchmark::benchmark)
  add_executable(vision_accuracy vision_accuracy.cpp)
  target_link_libraries(vision_accuracy PRIVATE vision_synthetic)
endif()
