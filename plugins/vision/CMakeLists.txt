# The vision system (paper section 2, figure 3): a plain algorithm library,
# tested and benchmarked directly, and the plugin whose stages adapt it.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(Ceres REQUIRED)

add_library(landing_vision STATIC
  src/conic.cpp
  src/contour_extractor.cpp
  src/denoise.cpp
  src/ellipse_fit.cpp
  src/intensity.cpp
  src/pad_detector.cpp
  src/pad_identifier.cpp
  src/pad_pattern.cpp
  src/pose_estimator.cpp
  src/undistortion_map.cpp
  src/vehicle_pose.cpp)
set_target_properties(landing_vision PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(landing_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(landing_vision PUBLIC landing_core Eigen3::Eigen)
# Of Ceres only its jets (automatic derivatives, header-only): the pose's
# Levenberg–Marquardt is ours, without the solver library's per-problem set-up
# and its dozen shared libraries to load (docs/vision.md, "Refinement").
target_include_directories(landing_vision PRIVATE
                           $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)

alight_add_plugin(vision SOURCES vision_stages.cpp frame_writer.cpp
                  LIBS landing_vision opencv_core nlohmann_json::nlohmann_json)
