# Camera capture (docs/camera-capture.md): frames from any GStreamer pipeline
# ending in an appsink, and a video file played as a camera. The capture is a
# plain library (camera_capture: GStreamer, libv4l2, no framework types),
# tested alone; the plugin `camera` (camera.gstreamer, replay.video) adapts it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSTREAMER REQUIRED IMPORTED_TARGET gstreamer-1.0 gstreamer-app-1.0 gstreamer-video-1.0)
pkg_check_modules(LIBV4L2 REQUIRED IMPORTED_TARGET libv4l2)

add_library(camera_capture STATIC
  src/clock_offset.cpp
  src/exposure_writer.cpp
  src/frame_queue.cpp
  src/gst_capture.cpp
  src/gst_common.cpp
  src/gst_publisher.cpp
  src/v4l2_controls.cpp
)
set_target_properties(camera_capture PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(camera_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(camera_capture PUBLIC cxx_std_20)
target_link_libraries(camera_capture PRIVATE PkgConfig::GSTREAMER PkgConfig::LIBV4L2)

alight_add_plugin(camera SOURCES src/camera_stages.cpp
                  LIBS camera_capture landing_core nlohmann_json::nlohmann_json)
