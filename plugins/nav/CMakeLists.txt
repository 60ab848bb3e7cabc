# Navigation: INS mechanisation (equation 4) and the error-state Kalman filter
# (equation 5, figure 4) as a plain library, and the `nav.filter` stage.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(nav_algorithms STATIC src/ins.cpp src/eskf.cpp src/prefilter.cpp)
set_target_properties(nav_algorithms PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(nav_algorithms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nav_algorithms PUBLIC landing_core Eigen3::Eigen)

alight_add_plugin(nav SOURCES nav_stages.cpp LIBS nav_algorithms landing_core nlohmann_json::nlohmann_json)
