# alight-ground: the ground station's tool (docs/ground.md). Its own executable: it
# needs no graph and no plugin, only DDS.
find_package(websocketpp REQUIRED)

# The file formats alone (OMG IDL, CDR; MCAP is the framework's, alight/mcap.hpp, shared
# with the onboard recorder), without DDS: what the fuzz targets read.
add_library(alight_ground_formats STATIC idl.cpp)
target_include_directories(alight_ground_formats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/framework/include)
target_link_libraries(alight_ground_formats PUBLIC alight_framework nlohmann_json::nlohmann_json)

add_library(alight_ground_lib STATIC ground.cpp foxglove.cpp ros2.cpp)
# websocketpp 0.8 does not compile as C++20 (template-ids as constructor names).
set_source_files_properties(foxglove.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
target_include_directories(alight_ground_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/framework/include)
target_link_libraries(alight_ground_lib PUBLIC alight_ground_formats alight_framework alight_dds_common
                      nlohmann_json::nlohmann_json Threads::Threads)

add_executable(alight-ground main.cpp)
target_link_libraries(alight-ground PRIVATE alight_ground_lib CLI11::CLI11)
install(TARGETS alight-ground RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
