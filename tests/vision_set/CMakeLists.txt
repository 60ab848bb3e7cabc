# The independent image set (README.md): scored by vision_set_score, and held
# to issue 16's targets by vision_set_tests.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
add_library(vision_set_scoring STATIC scorer.cpp)
target_link_libraries(vision_set_scoring PUBLIC landing_vision vision_synthetic opencv_imgcodecs opencv_core
                      nlohmann_json::nlohmann_json)
target_compile_definitions(vision_set_scoring PUBLIC VISION_SET_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_include_directories(vision_set_scoring PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(vision_set_score score_main.cpp)
target_link_libraries(vision_set_score PRIVATE vision_set_scoring)

add_executable(vision_set_tests vision_set_test.cpp)
target_link_libraries(vision_set_tests PRIVATE vision_set_scoring GTest::gtest_main)
gtest_discover_tests(vision_set_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 300)
