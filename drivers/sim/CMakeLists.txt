# The simulated world: a plain model library (vehicle, wind, IMU errors, PTU,
# hover controller; Eigen and the landing core's angles) and the `sim` plugin of thin stages over it.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(alight_sim_models STATIC
  src/hover_controller.cpp
  src/imu_model.cpp
  src/ptu_model.cpp
  src/vehicle_model.cpp
  src/wind_model.cpp
)
set_target_properties(alight_sim_models PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(alight_sim_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(alight_sim_models PUBLIC landing_core Eigen3::Eigen)

alight_add_plugin(sim SOURCES stages/sim_plugin.cpp LIBS alight_sim_models landing_core nlohmann_json::nlohmann_json)
