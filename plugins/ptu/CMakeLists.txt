# Pan/tilt control: the algorithm as a plain library, the stage over it.
add_library(landing_ptu STATIC src/ptu_controller.cpp)
set_target_properties(landing_ptu PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(landing_ptu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(landing_ptu PUBLIC landing_core)

# The stage interpolates PTU angles with the vision library's ptu_angles_at().
alight_add_plugin(ptu SOURCES ptu_stages.cpp LIBS landing_ptu landing_vision)
