# Landing control: the mode sequence of figure 5 and the outer loop of equation 6
# as a plain library; the `control.landing` stage, and `control.landing_report`,
# which judges a simulated landing against the truth.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(control_algorithms STATIC src/landing_controller.cpp)
set_target_properties(control_algorithms PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(control_algorithms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(control_algorithms PUBLIC landing_core Eigen3::Eigen)

alight_add_plugin(control SOURCES control_stages.cpp
                  LIBS control_algorithms landing_core nlohmann_json::nlohmann_json)
