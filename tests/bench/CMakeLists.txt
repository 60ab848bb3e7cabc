find_package(benchmark REQUIRED)

# bench_framework: cost of the runtime itself (docs/performance.md).
add_executable(bench_framework bench_framework.cpp)
target_compile_definitions(bench_framework PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_link_libraries(bench_framework PRIVATE alight_framework nlohmann_json::nlohmann_json benchmark::benchmark)
add_dependencies(bench_framework alight_plugin_testkit)

# bench_recording: the onboard recorder's cost and the replay's speed (docs/recording.md).
add_executable(bench_recording bench_recording.cpp)
target_compile_definitions(bench_recording PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_link_libraries(bench_recording PRIVATE alight_framework nlohmann_json::nlohmann_json benchmark::benchmark)
add_dependencies(bench_recording alight_plugin_landing_taps alight_plugin_sim alight_plugin_nav alight_plugin_control
                 alight_plugin_sim_camera alight_plugin_vision alight_plugin_exposure alight_plugin_ptu)

# The simulated world (drivers/sim): world step, wind, IMU, PTU, closed loop.
if(TARGET alight_sim_models)
  add_executable(sim_bench sim_bench.cpp)
  target_link_libraries(sim_bench PRIVATE alight_sim_models benchmark::benchmark)
endif()

# The simulated camera (drivers/sim_camera): one rendered and exposed frame at
# several sizes (docs/camera.md).
if(TARGET sim_camera_render)
  add_executable(bench_render bench_render.cpp)
  target_compile_definitions(bench_render PRIVATE ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_render PRIVATE sim_camera_render benchmark::benchmark)
endif()

# The vision pipeline: accuracy (vision_accuracy) on synthetic frames; speed
# (bench_vision) on rendered frames, side by side with OpenCV's contours and
# ellipses, AprilTag 3 and ArUco (docs/performance.md).
if(TARGET vision_synthetic)
  add_executable(vision_accuracy vision_accuracy.cpp)
  target_link_libraries(vision_accuracy PRIVATE vision_synthetic)
endif()
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d aruco)
find_package(PkgConfig REQUIRED)
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
if(TARGET sim_camera_render AND TARGET landing_vision)
  add_executable(bench_vision bench_vision.cpp)
  target_link_libraries(bench_vision PRIVATE landing_vision sim_camera_render vision_set_scoring opencv_core opencv_imgproc
                        opencv_calib3d opencv_aruco PkgConfig::APRILTAG benchmark::benchmark)
endif()
