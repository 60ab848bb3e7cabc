# MAVLink to an autopilot (docs/mavlink.md): the framing, the messages, the
# links and the vehicle track as a plain library (mavlink_link: no framework
# types; tested directly), and the stage mavlink.link over it.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(mavlink_link STATIC src/clock_map.cpp src/codec.cpp src/signing.cpp src/transport.cpp
            src/vehicle_track.cpp)
set_target_properties(mavlink_link PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(mavlink_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mavlink_link PUBLIC Eigen3::Eigen)

alight_add_plugin(mavlink SOURCES src/link_stage.cpp src/inspect_command.cpp
                  LIBS mavlink_link landing_common CLI11::CLI11)
