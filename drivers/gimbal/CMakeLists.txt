# Pan/tilt hardware (docs/ptu.md): the FLIR PTU's serial protocol as a plain
# library (tested alone), and the plugin `gimbal` with gimbal.mavlink (MAVLink
# gimbal protocol v2, over mavlink_link) and gimbal.flir_ptu, both with the
# ports of the simulated unit sim.ptu.
add_library(gimbal_protocols STATIC src/flir_ptu_protocol.cpp)
set_target_properties(gimbal_protocols PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(gimbal_protocols PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gimbal_protocols PUBLIC mavlink_link)

alight_add_plugin(gimbal SOURCES stages/gimbal_plugin.cpp LIBS gimbal_protocols landing_core)
