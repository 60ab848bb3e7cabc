# The far end of the hardware-in-the-loop rehearsal (docs/vehicle.md): the
# simulated autopilot as a plain library (hil_models, tested alone), and the
# plugin `hil` with hil.autopilot and hil.gimbal on MAVLink links.
add_library(hil_models STATIC src/guided_autopilot.cpp)
set_target_properties(hil_models PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(hil_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_models PUBLIC landing_core)

alight_add_plugin(hil SOURCES stages/hil_plugin.cpp
                  LIBS hil_models gimbal_protocols mavlink_link landing_core nlohmann_json::nlohmann_json)
