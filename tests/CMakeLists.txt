find_package(GTest REQUIRED)
include(GoogleTest)

# Plugins for the tests only: outside the built-in plugin folder, so that
# `alight plugins` shows users only real stages.
set(ALIGHT_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/plugins)
set(ALIGHT_BAD_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/bad_plugins)
alight_add_plugin(testkit SOURCES plugins/testkit.cpp OUTPUT_DIR ${ALIGHT_TEST_PLUGIN_DIR})
# Tap codecs for the testkit's messages (DDS taps in the tests).
alight_add_idl(testkit_idl ROOT ${CMAKE_CURRENT_SOURCE_DIR}/plugins/msg PACKAGES testkit_msgs
               INCLUDE_ROOTS ${ALIGHT_FRAMEWORK_MSG_DIR} LINK alight_framework_idl)
alight_idl_schemas(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/testkit_schemas.cpp FUNCTION testkit_schema
                   ROOTS ${CMAKE_CURRENT_SOURCE_DIR}/plugins/msg ${ALIGHT_FRAMEWORK_MSG_DIR} TYPES testkit_msgs/msg/Count)
alight_add_plugin(testkit_codecs SOURCES plugins/testkit_codecs.cpp ${CMAKE_CURRENT_BINARY_DIR}/testkit_schemas.cpp
                  LIBS testkit_idl OUTPUT_DIR ${ALIGHT_TEST_PLUGIN_DIR})
foreach(bad bad_abi no_descriptor duplicate missing_symbol)
  alight_add_plugin(${bad} SOURCES plugins/${bad}.cpp OUTPUT_DIR ${ALIGHT_BAD_PLUGIN_DIR})
endforeach()

# Under AddressSanitizer: Fast DDS 2.9 deletes its statistics writers through a
# base of another size (StatisticsWriterImpl, allocated 88 bytes, freed as a
# 56-byte RTPSWriter: new-delete-type-mismatch inside libfastrtps, at every
# participant's deletion). That one check is off for the tests that start DDS
# participants (tests/dds, tests/ground), and for them only.
set(ALIGHT_DDS_TEST_ENVIRONMENT "")
if(ALIGHT_SANITIZE MATCHES "address")
  set(ALIGHT_DDS_TEST_ENVIRONMENT ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:new_delete_type_mismatch=0")
endif()

set(ALIGHT_TEST_DEFINITIONS
  ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ALIGHT_BIN="$<TARGET_FILE:alight>"
  ALIGHT_PLUGIN_DIR="${ALIGHT_PLUGIN_OUTPUT_DIR}"
  ALIGHT_TEST_PLUGIN_DIR="${ALIGHT_TEST_PLUGIN_DIR}"
  ALIGHT_BAD_PLUGIN_DIR="${ALIGHT_BAD_PLUGIN_DIR}")

if(ALIGHT_BUILD_TESTS)
  add_executable(framework_tests
    framework/alloc_test.cpp
    framework/cli_test.cpp
    framework/connection_test.cpp
    framework/fault_test.cpp
    framework/graph_validation_test.cpp
    framework/graphs_test.cpp
    framework/histogram_test.cpp
    framework/param_test.cpp
    framework/plugin_loader_test.cpp
    framework/realtime_test.cpp
    framework/sim_test.cpp
    framework/stage_harness_test.cpp
    framework/test_util.cpp
  )
  target_compile_definitions(framework_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS})
  target_link_libraries(framework_tests PRIVATE alight_framework_internal alight_tutorial_algorithms
                        nlohmann_json::nlohmann_json GTest::gtest_main)
  add_dependencies(framework_tests alight alight_plugin_testkit alight_plugin_testkit_codecs alight_plugin_tutorial
                   alight_plugin_bad_abi alight_plugin_no_descriptor alight_plugin_duplicate alight_plugin_missing_symbol)
  gtest_discover_tests(framework_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS framework TIMEOUT 120)
endif()

# The landing system's suites, one folder an area (added as they exist).
if(ALIGHT_BUILD_TESTS)
  foreach(area common sim sim_camera vision vision_render vision_set nav control dds landing mavlink gimbal replay recording
               version ground cyclone camera hil package)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
      add_subdirectory(${area})
    endif()
  endforeach()
endif()

if(ALIGHT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
