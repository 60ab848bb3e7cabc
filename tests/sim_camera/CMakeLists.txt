# The simulated camera's tests (label sim): renderer geometry, antialiasing,
# exposure and noise, scene, the stage in a graph, and the commands.
find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d imgcodecs)

# Test-only stages (truth, PTU and exposure sources, an image sink), outside
# the built-in plugin folder.
set(SIM_CAMERA_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/sim_camera_plugins)
alight_add_plugin(camtest SOURCES camtest_stages.cpp LIBS landing_core OUTPUT_DIR ${SIM_CAMERA_TEST_PLUGIN_DIR})

add_executable(sim_camera_tests
  antialiasing_test.cpp
  commands_test.cpp
  exposure_test.cpp
  render_geometry_test.cpp
  scene_test.cpp
  stage_test.cpp
  test_scenes.cpp
)
target_compile_definitions(sim_camera_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS}
                           SIM_CAMERA_TEST_PLUGIN_DIR="${SIM_CAMERA_TEST_PLUGIN_DIR}")
target_link_libraries(sim_camera_tests PRIVATE sim_camera_render opencv_calib3d opencv_imgcodecs tinyxml2::tinyxml2
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(sim_camera_tests alight alight_plugin_sim_camera alight_plugin_camtest alight_tool_render alight_tool_pad)
gtest_discover_tests(sim_camera_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim TIMEOUT 120)
