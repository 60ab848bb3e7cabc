# Exposure control: the algorithm as a plain library, the stage over it.
add_library(landing_exposure STATIC src/exposure_controller.cpp)
set_target_properties(landing_exposure PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(landing_exposure PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

alight_add_plugin(exposure SOURCES exposure_stages.cpp LIBS landing_exposure landing_core)
