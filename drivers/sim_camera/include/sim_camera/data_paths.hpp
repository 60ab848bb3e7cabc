#pragma once
/// Where the camera's data files are.

#include <string>

namespace sim_camera {

/// The default calibration: cameras/default_384x288.yaml under
/// <prefix>/share/alight/cameras, found relative to the running executable (the
/// build tree has the same layout), else that of the source tree. Like
/// landing::Pad::default_path().
std::string default_camera_path();

}  // namespace sim_camera
