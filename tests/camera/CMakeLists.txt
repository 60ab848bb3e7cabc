# Camera capture (label camera), all on this machine without camera hardware:
# the capture library alone (queue, clock offset, control values, GStreamer
# pipelines of videotestsrc), camera.gstreamer and replay.video in graphs, and
# the pad found by the detector through a video file made at test time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSTREAMER REQUIRED IMPORTED_TARGET gstreamer-1.0)
add_executable(camera_tests capture_test.cpp stage_test.cpp replay_test.cpp stream_test.cpp gst_test_util.cpp
               ../framework/test_util.cpp)
target_include_directories(camera_tests PRIVATE ../framework)
target_compile_definitions(camera_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS}
                           SIM_CAMERA_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/sim_camera_plugins")
target_link_libraries(camera_tests PRIVATE camera_capture alight_framework PkgConfig::GSTREAMER
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(camera_tests alight alight_plugin_camera alight_plugin_replay alight_plugin_vision alight_plugin_sim_camera
                 alight_plugin_camtest alight_tool_render)
gtest_discover_tests(camera_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS camera TIMEOUT 180)
