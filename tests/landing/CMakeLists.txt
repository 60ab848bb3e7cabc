# Closed-loop landings in the simulated world, and the campaign tool.
add_executable(landing_tests landing_test.cpp faults_test.cpp campaign_shard_test.cpp ../framework/test_util.cpp)
target_include_directories(landing_tests PRIVATE ../framework)
target_compile_definitions(landing_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_link_libraries(landing_tests PRIVATE alight_framework nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(landing_tests alight alight_plugin_sim alight_plugin_nav alight_plugin_control
                 alight_plugin_sim_camera alight_plugin_vision alight_plugin_exposure alight_plugin_ptu
                 alight_tool_campaign)
gtest_discover_tests(landing_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim TIMEOUT 300)
