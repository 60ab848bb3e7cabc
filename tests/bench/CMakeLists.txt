find_package(benchmark REQUIRED)

# The simulated world (drivers/sim): world step, wind, IMU, PTU, closed loop.
if(TARGET alight_sim_models)
  add_executable(sim_bench sim_bench.cpp)
  target_link_libraries(sim_bench PRIVATE alight_sim_models benchmark::benchmark)
endif()
