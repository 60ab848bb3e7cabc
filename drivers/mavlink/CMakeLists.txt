# MAVLink to an autopilot (docs/mavlink.md): the framing, the messages, the
# links and the vehicle track as a plain library (mavlink_link: no framework
# types; tested directly), and the stage mavlink.link over it.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)

# The common dialect's table, generated at build time from the published
# definitions in the npm package mavlink-mappings (pinned in
# tests/mavlink/js/package-lock.json with the node-mavlink the tests use):
# `npm ci` there when its node_modules is missing or older than the lock file.
find_program(NODE_PROGRAM NAMES node nodejs REQUIRED)
find_program(NPM_PROGRAM npm REQUIRED)
set(MAVLINK_JS_DIR ${PROJECT_SOURCE_DIR}/tests/mavlink/js)
set(MAVLINK_JS_INSTALLED ${MAVLINK_JS_DIR}/node_modules/.package-lock.json)
add_custom_command(OUTPUT ${MAVLINK_JS_INSTALLED}
  COMMAND ${NPM_PROGRAM} ci --no-fund --no-audit --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${MAVLINK_JS_INSTALLED}
  WORKING_DIRECTORY ${MAVLINK_JS_DIR}
  DEPENDS ${MAVLINK_JS_DIR}/package.json ${MAVLINK_JS_DIR}/package-lock.json
  COMMENT "npm ci in tests/mavlink/js (the published MAVLink definitions, node-mavlink)")
add_custom_target(mavlink_js DEPENDS ${MAVLINK_JS_INSTALLED})
set(MAVLINK_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(MAVLINK_DIALECT_TABLE ${MAVLINK_GENERATED_DIR}/mavlink/generated/common_dialect.hpp)
add_custom_command(OUTPUT ${MAVLINK_DIALECT_TABLE}
  COMMAND ${NODE_PROGRAM} ${CMAKE_CURRENT_SOURCE_DIR}/tools/dialect_table.js
          ${MAVLINK_JS_DIR}/node_modules ${MAVLINK_DIALECT_TABLE}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/dialect_table.js ${MAVLINK_JS_INSTALLED}
  COMMENT "The MAVLink common dialect's table from mavlink-mappings")

add_library(mavlink_link STATIC src/clock_map.cpp src/codec.cpp src/dialect.cpp src/signing.cpp
            src/transport.cpp src/vehicle_track.cpp ${MAVLINK_DIALECT_TABLE})
# dialect.cpp checks every message's CRC_EXTRA at compile time, in more constexpr
# steps than clang's default limit (2^20) allows; GCC's limit is far higher.
set_source_files_properties(src/dialect.cpp PROPERTIES COMPILE_OPTIONS
                            "$<$<CXX_COMPILER_ID:Clang>:-fconstexpr-steps=100000000>")
set_target_properties(mavlink_link PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(mavlink_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${MAVLINK_GENERATED_DIR})
target_link_libraries(mavlink_link PUBLIC Eigen3::Eigen PRIVATE OpenSSL::Crypto)

alight_add_plugin(mavlink SOURCES src/link_stage.cpp LIBS mavlink_link landing_core)
