add_library(alight_framework SHARED
  src/describe.cpp
  src/engine.cpp
  src/executor.cpp
  src/graph.cpp
  src/graph_builder.cpp
  src/graph_file.cpp
  src/message_pool.cpp
  src/monitor.cpp
  src/param.cpp
  src/plugin_registry.cpp
  src/ports.cpp
  src/realtime_scheduler.cpp
  src/sim_scheduler.cpp
)
add_library(alight::framework ALIAS alight_framework)
set_target_properties(alight_framework PROPERTIES OUTPUT_NAME alight VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(alight_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(alight_framework PUBLIC Threads::Threads PRIVATE tinyxml2::tinyxml2 nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
install(TARGETS alight_framework LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/alight DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Internal headers, for the command line and the tests.
add_library(alight_framework_internal INTERFACE)
target_include_directories(alight_framework_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(alight_framework_internal INTERFACE alight_framework)

add_executable(alight apps/alight_main.cpp apps/plugins_command.cpp)
target_compile_definitions(alight PRIVATE ALIGHT_VERSION="${PROJECT_VERSION}")
target_link_libraries(alight PRIVATE alight_framework_internal CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS alight RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
