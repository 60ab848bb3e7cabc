# alight-ground's command line and its ros2-profile recordings (labels ground and dds):
# the .msg made from the IDL, the options, and a recording of the landing read back with
# @mcap/core and Foxglove's ROS 2 readers from js/ (pinned in its package-lock.json;
# scripts/test runs `npm ci` there, as for tests/dds/js).
set(GROUND_JS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/js)
add_executable(ground_tests ros2_test.cpp ground_cli_test.cpp ../framework/test_util.cpp)
target_compile_definitions(ground_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS}
                           ALIGHT_GROUND_BIN="$<TARGET_FILE:alight-ground>" GROUND_JS_DIR="${GROUND_JS_DIR}"
                           GROUND_NODE="${NODE_PROGRAM}")
target_link_libraries(ground_tests PRIVATE alight_ground_lib landing_tap_codecs nlohmann_json::nlohmann_json
                      GTest::gtest_main)
add_dependencies(ground_tests alight alight-ground alight_plugin_testkit alight_plugin_testkit_codecs
                 alight_plugin_landing_taps)
# Ros2Msg and Ros2Qos are pure functions (label ground: scripts/test runs them under
# the sanitizers); the others start DDS participants on loopback, one test at a time
# with the other DDS suites.
gtest_discover_tests(ground_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "Ros2Msg.*:Ros2Qos.*"
                     PROPERTIES LABELS ground TIMEOUT 60)
gtest_discover_tests(ground_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-Ros2Msg.*:Ros2Qos.*"
                     PROPERTIES LABELS dds TIMEOUT 180 RESOURCE_LOCK dds ${ALIGHT_DDS_TEST_ENVIRONMENT})
