# The landing domain's core (landing/README.md): message types, typed enums, the
# pad model and loader, the camera model, frames and angles. A static library
# that the landing plugins, the drivers and the tools link; it depends on the
# framework only.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core)
find_package(ZLIB REQUIRED)

add_library(landing_core STATIC src/mode.cpp src/pad.cpp src/camera_model.cpp src/data_paths.cpp src/image_header.cpp src/png.cpp)
set_target_properties(landing_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(landing_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(landing_core PUBLIC alight::framework Eigen3::Eigen opencv_core PRIVATE tinyxml2::tinyxml2 nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_definitions(landing_core PRIVATE ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Data files beside the binaries, as an install has them: <prefix>/share/alight/{pads,cameras}.
add_custom_target(landing_data ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/pads ${PROJECT_BINARY_DIR}/share/alight/pads
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/cameras ${PROJECT_BINARY_DIR}/share/alight/cameras)
add_dependencies(landing_core landing_data)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/pads ${PROJECT_SOURCE_DIR}/cameras DESTINATION ${CMAKE_INSTALL_DATADIR}/alight)

# In the SDK (cmake/AlightPackage.cmake) as alight::landing_core, with its headers
# and the landing messages' IDL packages (landing/msg), in the dev component.
add_library(alight::landing_core ALIAS landing_core)
install(TARGETS landing_core EXPORT alightLandingTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(DIRECTORY include/landing DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(DIRECTORY msg/ DESTINATION ${CMAKE_INSTALL_DATADIR}/alight/idl COMPONENT dev)
