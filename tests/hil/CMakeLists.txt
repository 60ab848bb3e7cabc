# The hardware-in-the-loop rehearsal (label hil): the stand-in autopilot alone, and
# `alight hil` flying graphs/vehicle_ardupilot.xml against graphs/hil_world.xml on 127.0.0.1.
add_executable(hil_tests guided_autopilot_test.cpp rehearsal_test.cpp ../framework/test_util.cpp)
target_include_directories(hil_tests PRIVATE ../framework)
target_compile_definitions(hil_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_link_libraries(hil_tests PRIVATE hil_models alight_framework nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(hil_tests alight alight_tool_hil_rehearsal alight_plugin_hil alight_plugin_sim alight_plugin_sim_camera
                 alight_plugin_camera alight_plugin_mavlink alight_plugin_gimbal alight_plugin_vision
                 alight_plugin_exposure alight_plugin_ptu alight_plugin_nav alight_plugin_control
                 alight_plugin_landing_taps)
gtest_discover_tests(hil_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hil TIMEOUT 240)
