# The MAVLink driver's tests (label mavlink): framing, messages, the UDP link,
# and the stage in a graph against stand-in autopilots on 127.0.0.1 (ours, and
# node-mavlink's from js/).
set(MAVLINK_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/mavlink_plugins)
alight_add_plugin(mavtest SOURCES mavtest_stages.cpp LIBS landing_core OUTPUT_DIR ${MAVLINK_TEST_PLUGIN_DIR})

add_executable(mavlink_tests clock_map_test.cpp codec_test.cpp link_stage_test.cpp signing_test.cpp
               vehicle_track_test.cpp)
# The other implementation's stand-ins (node-mavlink) run from js/ with the build's node.
target_compile_definitions(mavlink_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS}
                           MAVLINK_TEST_PLUGIN_DIR="${MAVLINK_TEST_PLUGIN_DIR}"
                           MAVLINK_JS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/js" MAVLINK_NODE="${NODE_PROGRAM}")
target_link_libraries(mavlink_tests PRIVATE mavlink_link landing_core alight_framework
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(mavlink_tests alight alight_plugin_mavlink alight_plugin_mavtest alight_tool_mavlink_inspect mavlink_js)
gtest_discover_tests(mavlink_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mavlink TIMEOUT 120)
