# What the landing plugins share: message types, the pad model and loader, the
# camera model, frames. A static library linked into each landing plugin.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core)
find_package(ZLIB REQUIRED)

add_library(landing_common STATIC src/pad.cpp src/camera_model.cpp src/data_paths.cpp src/image_header.cpp src/png.cpp)
set_target_properties(landing_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(landing_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(landing_common PUBLIC alight::framework Eigen3::Eigen opencv_core PRIVATE tinyxml2::tinyxml2 nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_definitions(landing_common PRIVATE ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Data files beside the binaries, as an install has them: <prefix>/share/alight/{pads,cameras}.
add_custom_target(landing_data ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/pads ${PROJECT_BINARY_DIR}/share/alight/pads
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/cameras ${PROJECT_BINARY_DIR}/share/alight/cameras)
add_dependencies(landing_common landing_data)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/pads ${PROJECT_SOURCE_DIR}/cameras DESTINATION ${CMAKE_INSTALL_DATADIR}/alight)
