# The pan/tilt drivers' tests (label gimbal): the FLIR PTU protocol alone, the
# stages in real-time graphs against stand-ins — a FLIR PTU on a
# pseudo-terminal, node-mavlink's gimbal device (tests/mavlink/js) on 127.0.0.1.
set(GIMBAL_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/gimbal_plugins)
alight_add_plugin(gimbaltest SOURCES gimbaltest_stages.cpp LIBS landing_core OUTPUT_DIR ${GIMBAL_TEST_PLUGIN_DIR})

add_executable(gimbal_tests flir_ptu_protocol_test.cpp flir_ptu_stage_test.cpp mavlink_gimbal_test.cpp)
target_compile_definitions(gimbal_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS}
                           GIMBAL_TEST_PLUGIN_DIR="${GIMBAL_TEST_PLUGIN_DIR}"
                           MAVLINK_JS_DIR="${PROJECT_SOURCE_DIR}/tests/mavlink/js" MAVLINK_NODE="${NODE_PROGRAM}")
target_link_libraries(gimbal_tests PRIVATE gimbal_protocols landing_core alight_framework
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(gimbal_tests alight_plugin_gimbal alight_plugin_gimbaltest mavlink_js)
gtest_discover_tests(gimbal_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gimbal TIMEOUT 120)

# The main graph with its pan/tilt unit swapped: it loads every landing plugin
# (the release build's; the debug suite leaves it out, as Graphs.*).
add_executable(gimbal_graph_tests ptu_control_swap_test.cpp)
target_compile_definitions(gimbal_graph_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_link_libraries(gimbal_graph_tests PRIVATE alight_framework GTest::gtest_main)
add_dependencies(gimbal_graph_tests alight_plugin_gimbal alight_plugin_sim alight_plugin_sim_camera
                 alight_plugin_vision alight_plugin_exposure alight_plugin_ptu alight_plugin_nav
                 alight_plugin_control)
gtest_discover_tests(gimbal_graph_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "gimbal;graph" TIMEOUT 120)
