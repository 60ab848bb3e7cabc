find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)

# TEST ONLY: synthetic frames until the simulated camera renderer exists.
add_library(vision_synthetic STATIC synthetic_image.cpp pose_grid.cpp)
set_target_properties(vision_synthetic PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(vision_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vision_synthetic PUBLIC landing_vision opencv_core opencv_imgproc)

add_executable(vision_tests
  contour_extractor_test.cpp
  ellipse_fit_test.cpp
  conic_test.cpp
  pad_identifier_test.cpp
  pose_estimator_test.cpp
  pad_detector_test.cpp
  noise_model_test.cpp
  false_positive_test.cpp
  vehicle_pose_test.cpp
  controllers_test.cpp
  rendered_accuracy_test.cpp)
target_compile_definitions(vision_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_link_libraries(vision_tests PRIVATE vision_synthetic landing_envelope landing_exposure landing_ptu opencv_calib3d
                      GTest::gtest_main)
gtest_discover_tests(vision_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 300)

# Stages through the framework, on the test plugin's synthetic scene, and the
# `alight detect` and `alight envelope` commands.
alight_add_plugin(vision_testkit SOURCES vision_testkit.cpp LIBS vision_synthetic OUTPUT_DIR ${ALIGHT_TEST_PLUGIN_DIR})
add_executable(vision_stage_tests stages_test.cpp detect_command_test.cpp envelope_command_test.cpp)
target_compile_definitions(vision_stage_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_link_libraries(vision_stage_tests PRIVATE vision_synthetic alight::framework opencv_imgcodecs
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(vision_stage_tests alight alight_plugin_vision alight_plugin_exposure alight_plugin_ptu
                 alight_plugin_vision_testkit alight_tool_envelope alight_tool_detect)
gtest_discover_tests(vision_stage_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stage TIMEOUT 300)
