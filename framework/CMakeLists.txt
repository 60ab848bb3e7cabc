# DDS: the framework's own message types (msg/), generated at build time, and what
# the onboard taps and the ground tool share (dds/).
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
alight_add_idl(alight_framework_idl ROOT ${CMAKE_CURRENT_SOURCE_DIR}/msg
               PACKAGES builtin_interfaces std_msgs diagnostic_msgs alight_msgs)
set(ALIGHT_FRAMEWORK_MSG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/msg CACHE INTERNAL "")
alight_idl_schemas(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/framework_schemas.cpp FUNCTION alight_framework_schema
                   ROOTS ${CMAKE_CURRENT_SOURCE_DIR}/msg
                   TYPES diagnostic_msgs/msg/DiagnosticArray alight_msgs/msg/TimingEvent alight_msgs/msg/TypeSchema
                         std_msgs/msg/Header)
add_library(alight_dds_common STATIC dds/dds_common.cpp ${CMAKE_CURRENT_BINARY_DIR}/framework_schemas.cpp)
set_target_properties(alight_dds_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(alight_dds_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dds)
target_link_libraries(alight_dds_common PUBLIC fastrtps fastcdr alight_framework_idl)

# The Fast DDS profiles files of docs/ground.md, beside the binaries as an install has them.
add_custom_target(alight_dds_profiles ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/dds/profiles ${PROJECT_BINARY_DIR}/share/alight/dds)
install(DIRECTORY dds/profiles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/alight/dds)

# The version, from project(... VERSION): alight/version.hpp in the build tree.
set(ALIGHT_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
configure_file(version.hpp.in ${ALIGHT_GENERATED_INCLUDE_DIR}/alight/version.hpp @ONLY)

add_library(alight_framework SHARED
  src/dds_taps.cpp
  src/recorder.cpp
  src/replay.cpp
  src/checks.cpp
  src/describe.cpp
  src/engine.cpp
  src/executor.cpp
  src/faults.cpp
  src/graph.cpp
  src/graph_builder.cpp
  src/graph_file.cpp
  src/mcap.cpp
  src/message_pool.cpp
  src/monitor.cpp
  src/param.cpp
  src/plugin_registry.cpp
  src/ports.cpp
  src/realtime_scheduler.cpp
  src/sim_scheduler.cpp
  src/stage_harness.cpp
)
add_library(alight::framework ALIAS alight_framework)
set_target_properties(alight_framework PROPERTIES OUTPUT_NAME alight VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(alight_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${ALIGHT_GENERATED_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(alight_framework PUBLIC Threads::Threads
                      PRIVATE tinyxml2::tinyxml2 nlohmann_json::nlohmann_json alight_dds_common PkgConfig::ZSTD ${CMAKE_DL_LIBS})
set_source_files_properties(src/plugin_registry.cpp PROPERTIES
  COMPILE_DEFINITIONS ALIGHT_PLUGIN_DIR_FROM_BIN="${ALIGHT_PLUGIN_DIR_FROM_BIN}")
# The SDK (cmake/AlightPackage.cmake): alight::framework, its headers in the dev component.
target_compile_features(alight_framework PUBLIC cxx_std_20)
set_target_properties(alight_framework PROPERTIES EXPORT_NAME framework)
install(TARGETS alight_framework EXPORT alightTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT dev)
install(DIRECTORY include/alight DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(FILES ${ALIGHT_GENERATED_INCLUDE_DIR}/alight/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/alight
        COMPONENT dev)
# The public headers that need more than the framework, each an interface target
# that brings what it includes: alight/tap_cdr.hpp (Fast CDR, a tap codec's
# serialiser), alight/cli_checks.hpp (CLI11, a command module's options).
add_library(alight_tap_cdr INTERFACE)
target_link_libraries(alight_tap_cdr INTERFACE alight_framework fastcdr)
add_library(alight_cli INTERFACE)
target_link_libraries(alight_cli INTERFACE alight_framework CLI11::CLI11)
foreach(part tap_cdr cli)
  add_library(alight::${part} ALIAS alight_${part})
  set_target_properties(alight_${part} PROPERTIES EXPORT_NAME ${part})
endforeach()
install(TARGETS alight_tap_cdr EXPORT alightTapCdrTargets)
install(TARGETS alight_cli EXPORT alightCliTargets)
# The framework's IDL packages, for a plugin's own IDL that includes them (alight_add_idl INCLUDE_ROOTS).
install(DIRECTORY msg/ DESTINATION ${CMAKE_INSTALL_DATADIR}/alight/idl COMPONENT dev)

# Internal headers, for the command line and the tests.
add_library(alight_framework_internal INTERFACE)
target_include_directories(alight_framework_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(alight_framework_internal INTERFACE alight_framework)

add_dependencies(alight_framework alight_dds_profiles)

add_executable(alight apps/alight_main.cpp apps/plugins_command.cpp apps/record_commands.cpp)
target_link_libraries(alight PRIVATE alight_framework_internal CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS alight RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
