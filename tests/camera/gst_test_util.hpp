#pragma once
// GStreamer for the camera tests: runs a pipeline to its end (to make the
// video files the replay tests play).

#include <string>

namespace gsttest {

/// Runs `pipeline` (gst-launch syntax) until its end of stream; "" when it
/// got there, else GStreamer's error (or "timed out").
std::string run_to_end(const std::string& pipeline, double timeout_s = 60);

}  // namespace gsttest
