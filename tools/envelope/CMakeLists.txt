# The vision system's accuracy over the landing envelope (the paper's figure 6):
# a plain library over the detector and the simulated camera's renderer, tested
# directly, and the command `alight envelope` (docs/vision.md).
add_library(landing_envelope STATIC src/envelope.cpp)
set_target_properties(landing_envelope PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(landing_envelope PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(landing_envelope PUBLIC landing_vision sim_camera_render)

alight_add_tool(envelope SOURCES envelope_command.cpp
                LIBS landing_envelope landing_core nlohmann_json::nlohmann_json CLI11::CLI11)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_envelope.py DESTINATION ${CMAKE_INSTALL_DATADIR}/alight/scripts)
