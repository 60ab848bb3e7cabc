# libFuzzer targets, one a parser of outside data (docs/fuzzing.md). Built by the
# preset fuzz (clang, ALIGHT_BUILD_FUZZERS): every library here is compiled with
# -fsanitize=fuzzer-no-link,address,undefined; each target links the fuzzer's main.
# `scripts/fuzz` builds the target `fuzzers` and runs them on fuzz/corpus/<name>/.

# The testkit's stages for the graph files the graph fuzzer builds (beside the
# tutorial's, in the built-in folder), outside the built-in folder as in tests/.
set(ALIGHT_FUZZ_PLUGIN_DIR ${PROJECT_BINARY_DIR}/fuzz/plugins)
alight_add_plugin(testkit SOURCES ${PROJECT_SOURCE_DIR}/tests/plugins/testkit.cpp OUTPUT_DIR ${ALIGHT_FUZZ_PLUGIN_DIR})

# Real message schemas for the CDR decoder: the framework's, and the landing
# messages' (ROS 2 layouts).
alight_idl_schemas(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzz_schemas.cpp FUNCTION fuzz_schema
                   ROOTS ${PROJECT_SOURCE_DIR}/landing/msg ${ALIGHT_FRAMEWORK_MSG_DIR}
                   TYPES diagnostic_msgs/msg/DiagnosticArray alight_msgs/msg/TimingEvent alight_msgs/msg/TypeSchema
                         sensor_msgs/msg/Imu sensor_msgs/msg/Image geometry_msgs/msg/PoseWithCovarianceStamped
                         landing_msgs/msg/PadDetection landing_msgs/msg/NavState)

add_custom_target(fuzzers)
# alight_add_fuzzer(NAME SOURCES... LIBS...): NAME_fuzz in bin/.
function(alight_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cpp ${F_SOURCES})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzz PRIVATE ${F_LIBS})
  target_compile_definitions(${name}_fuzz PRIVATE ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             ALIGHT_FUZZ_PLUGIN_DIR="${ALIGHT_FUZZ_PLUGIN_DIR}" ALIGHT_PLUGIN_DIR="${ALIGHT_PLUGIN_OUTPUT_DIR}")
  add_dependencies(fuzzers ${name}_fuzz)
endfunction()

alight_add_fuzzer(graph LIBS alight_framework_internal)
add_dependencies(graph_fuzz alight_plugin_testkit alight_plugin_tutorial)
alight_add_fuzzer(param LIBS alight_framework)
alight_add_fuzzer(pad LIBS landing_core)
alight_add_fuzzer(camera LIBS landing_core)
alight_add_fuzzer(image_header LIBS landing_core)
alight_add_fuzzer(detector LIBS landing_vision)
# The pose's Levenberg–Marquardt on jets is most of a frame's time, and tracing
# its comparisons for the fuzzer took 40 % of it: its branches are still covered.
target_compile_options(landing_vision PRIVATE -fno-sanitize-coverage=trace-cmp)
alight_add_fuzzer(mavlink LIBS mavlink_link)
alight_add_fuzzer(signing LIBS mavlink_link)
alight_add_fuzzer(mcap LIBS alight_ground_formats)
alight_add_fuzzer(idl LIBS alight_ground_formats)
alight_add_fuzzer(cdr SOURCES ${CMAKE_CURRENT_BINARY_DIR}/fuzz_schemas.cpp LIBS alight_ground_formats)
