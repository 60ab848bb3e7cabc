# MAVLink to an autopilot (docs/mavlink.md): the framing and the messages as a
# plain library (mavlink_link: no framework types; tested directly), and the
# stage mavlink.link over it.

add_library(mavlink_link STATIC src/codec.cpp src/transport.cpp)
set_target_properties(mavlink_link PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(mavlink_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

alight_add_plugin(mavlink SOURCES src/link_stage.cpp LIBS mavlink_link landing_common)
