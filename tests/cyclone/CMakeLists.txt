# A second DDS implementation (label dds): a subscriber built with Debian's Cyclone DDS
# (cyclonedds-dev, and cyclonedds-tools for idlc), its C types generated at build time by
# Cyclone's idlc from the same IDL files alight publishes with, takes the landing taps and
# rt/alight/timing of a running graph on loopback; a publisher built with it is recorded
# by alight-ground and decoded by its IDL reader. Built when Cyclone is found (scripts/test
# installs it, so CI always builds it).
find_package(CycloneDDS CONFIG QUIET)
find_program(CYCLONEDDS_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT CYCLONEDDS_IDLC)
  message(STATUS "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found: the second-vendor test is not built")
  return()
endif()
enable_language(C)

# The IDL roots: the framework's, and the landing messages' wherever they live.
file(GLOB landing_roots ${PROJECT_SOURCE_DIR}/*/msg/landing_msgs ${PROJECT_SOURCE_DIR}/*/*/msg/landing_msgs)
list(LENGTH landing_roots n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "tests/cyclone: expected one landing_msgs IDL folder, found: ${landing_roots}")
endif()
get_filename_component(landing_root ${landing_roots} DIRECTORY)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/cyclone_gen)
file(GLOB_RECURSE all_idls CONFIGURE_DEPENDS ${ALIGHT_FRAMEWORK_MSG_DIR}/*.idl ${landing_root}/*.idl)
set(sources "")
foreach(root ${ALIGHT_FRAMEWORK_MSG_DIR} ${landing_root})
  file(GLOB_RECURSE idls CONFIGURE_DEPENDS ${root}/*.idl)
  foreach(idl ${idls})
    file(RELATIVE_PATH rel ${root} ${idl})
    string(REGEX REPLACE "\\.idl$" "" stem ${rel})
    add_custom_command(
      OUTPUT ${gen}/${stem}.c ${gen}/${stem}.h
      COMMAND ${CYCLONEDDS_IDLC} -Wno-implicit-extensibility -x final -I ${ALIGHT_FRAMEWORK_MSG_DIR} -I ${landing_root}
              -b ${root} -o ${gen} ${idl}
      DEPENDS ${all_idls}
      COMMENT "idlc: ${rel}"
      VERBATIM)
    list(APPEND sources ${gen}/${stem}.c)
  endforeach()
endforeach()
add_library(cyclone_landing_types STATIC ${sources})
target_include_directories(cyclone_landing_types PUBLIC ${gen})
target_compile_options(cyclone_landing_types PRIVATE -w)  # generated code
target_link_libraries(cyclone_landing_types PUBLIC CycloneDDS::ddsc)

add_executable(cyclone_subscriber cyclone_subscriber.cpp)
target_link_libraries(cyclone_subscriber PRIVATE cyclone_landing_types nlohmann_json::nlohmann_json)

add_executable(cyclone_publisher cyclone_publisher.cpp)
target_link_libraries(cyclone_publisher PRIVATE cyclone_landing_types)

add_executable(cyclone_tests cyclone_test.cpp ../framework/test_util.cpp)
target_compile_definitions(cyclone_tests PRIVATE ${ALIGHT_TEST_DEFINITIONS}
                           CYCLONE_SUBSCRIBER="$<TARGET_FILE:cyclone_subscriber>"
                           CYCLONE_PUBLISHER="$<TARGET_FILE:cyclone_publisher>"
                           ALIGHT_GROUND_BIN="$<TARGET_FILE:alight-ground>"
                           CYCLONE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/loopback.xml")
target_link_libraries(cyclone_tests PRIVATE alight_framework_internal alight_ground_lib landing_tap_codecs
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(cyclone_tests alight alight-ground cyclone_subscriber cyclone_publisher alight_plugin_landing_taps)
gtest_discover_tests(cyclone_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds TIMEOUT 180 RESOURCE_LOCK dds)
