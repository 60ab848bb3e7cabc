# The vision library on frames of the simulated camera (label unit): what the
# synthetic frames of tests/vision do not have, such as the helicopter's shadow.
add_executable(vision_render_tests rendered_frames_test.cpp degraded_frames_test.cpp)
target_compile_definitions(vision_render_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_link_libraries(vision_render_tests PRIVATE landing_vision sim_camera_render GTest::gtest_main)
gtest_discover_tests(vision_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 120)
