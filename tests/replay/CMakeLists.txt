# Replayed frames (label replay): a simulated flight's frames written by
# vision.frame_writer and played back by replay.images give the same pixels
# and the same detections; bad folders and files are clear errors.
add_executable(replay_tests replay_test.cpp ../framework/test_util.cpp)
target_include_directories(replay_tests PRIVATE ../framework)
target_compile_definitions(replay_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS}
                           SIM_CAMERA_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/sim_camera_plugins")
target_link_libraries(replay_tests PRIVATE alight_framework nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(replay_tests alight_plugin_replay alight_plugin_vision alight_plugin_sim
                 alight_plugin_sim_camera alight_plugin_camtest)
gtest_discover_tests(replay_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS replay TIMEOUT 120)
