# The version, set once in project(... VERSION), as every program and file says it (label unit).
add_executable(version_tests version_test.cpp ../framework/test_util.cpp)
target_compile_definitions(version_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS} ALIGHT_PROJECT_VERSION="${PROJECT_VERSION}"
                           ALIGHT_GROUND_BIN="$<TARGET_FILE:alight-ground>")
target_link_libraries(version_tests PRIVATE alight_framework_internal alight_ground_lib nlohmann_json::nlohmann_json
                      GTest::gtest_main)
add_dependencies(version_tests alight alight-ground alight_plugin_testkit)
gtest_discover_tests(version_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 60)
