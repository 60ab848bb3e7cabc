find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d imgcodecs)
add_executable(common_tests pad_test.cpp camera_model_test.cpp frames_test.cpp image_header_test.cpp mode_test.cpp
               png_test.cpp)
target_compile_definitions(common_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_link_libraries(common_tests PRIVATE landing_core opencv_calib3d opencv_imgcodecs GTest::gtest_main)
gtest_discover_tests(common_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
