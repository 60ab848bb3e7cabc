# The MAVLink driver's tests (label mavlink): framing, messages, the UDP link,
# and the stage in a graph against a stand-in autopilot on 127.0.0.1.
set(MAVLINK_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/mavlink_plugins)
alight_add_plugin(mavtest SOURCES mavtest_stages.cpp LIBS landing_common OUTPUT_DIR ${MAVLINK_TEST_PLUGIN_DIR})

add_executable(mavlink_tests clock_map_test.cpp codec_test.cpp link_stage_test.cpp signing_test.cpp
               vehicle_track_test.cpp)
target_compile_definitions(mavlink_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS}
                           MAVLINK_TEST_PLUGIN_DIR="${MAVLINK_TEST_PLUGIN_DIR}")
target_link_libraries(mavlink_tests PRIVATE mavlink_link landing_common alight_framework
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(mavlink_tests alight alight_plugin_mavlink alight_plugin_mavtest)
gtest_discover_tests(mavlink_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mavlink TIMEOUT 120)
