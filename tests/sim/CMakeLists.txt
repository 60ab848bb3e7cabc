# The simulated world: its models directly (fast, long statistics), and
# graphs/sim_world.xml through the framework.
add_executable(sim_tests
  hover_controller_test.cpp
  imu_model_test.cpp
  ptu_model_test.cpp
  sim_graph_test.cpp
  sim_stages_test.cpp
  vehicle_model_test.cpp
  wind_model_test.cpp
)
target_compile_definitions(sim_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_include_directories(sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/drivers/sim)
target_link_libraries(sim_tests PRIVATE alight_sim_models alight::framework nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(sim_tests alight_plugin_sim)
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim TIMEOUT 120)
