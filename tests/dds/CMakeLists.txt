# DDS taps and alight-ground, end to end on loopback (label dds). The Node checks in
# js/ need `npm ci` there (scripts/test runs it).
add_executable(dds_tests dds_test.cpp ../framework/test_util.cpp)
target_compile_definitions(dds_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS}
                           ALIGHT_GROUND_BIN="$<TARGET_FILE:alight-ground>" ALIGHT_BUILD_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(dds_tests PRIVATE alight_framework_internal alight_ground_lib landing_tap_codecs
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(dds_tests alight alight-ground alight_plugin_testkit alight_plugin_testkit_codecs alight_plugin_landing_taps)
# One DDS test at a time: each takes a domain of its own, but their taps and
# ground tools on one machine then never meet, whatever the domain numbers.
# The two that compare a realtime run's timing or sample counts with another's
# run with nothing else beside them: with the sim tests on the other core, the
# machine's noise alone moved a deadline-miss count by four (2026-12-16).
set(dds_timed "DdsTaps.AStalledSubscriberChangesNoOnboardTiming:DdsTaps.RecordThenReplay*")
gtest_discover_tests(dds_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${dds_timed}"
                     PROPERTIES LABELS dds TIMEOUT 120 RESOURCE_LOCK dds ${ALIGHT_DDS_TEST_ENVIRONMENT})
gtest_discover_tests(dds_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${dds_timed}"
                     PROPERTIES LABELS dds TIMEOUT 120 RUN_SERIAL TRUE ${ALIGHT_DDS_TEST_ENVIRONMENT})
