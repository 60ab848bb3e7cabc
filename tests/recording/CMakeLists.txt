# Flight recordings (label recording, docs/recording.md): the lossless codec of every
# message type, a killed run's file, a blocking and a full disk, rollover, layouts
# refused, and the replay of a realtime landing reproduced bit for bit.
add_executable(recording_tests codec_test.cpp recorder_test.cpp replay_test.cpp ../framework/test_util.cpp)
target_include_directories(recording_tests PRIVATE ../framework ${PROJECT_SOURCE_DIR}/plugins/landing_taps)
target_compile_definitions(recording_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_link_libraries(recording_tests PRIVATE alight_framework landing_core nlohmann_json::nlohmann_json GTest::gtest_main
                      ${CMAKE_DL_LIBS})
add_dependencies(recording_tests alight alight_plugin_testkit alight_plugin_testkit_codecs alight_plugin_tutorial
                 alight_plugin_landing_taps alight_plugin_sim alight_plugin_nav alight_plugin_control
                 alight_plugin_sim_camera alight_plugin_vision alight_plugin_exposure alight_plugin_ptu)
gtest_discover_tests(recording_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS recording TIMEOUT 300)
