#pragma once
// What the GStreamer ends of the camera library (GstCapture, GstPublisher) share:
// initialisation, a pipeline parsed from its description, errors as text.

#include <gst/gst.h>

#include <string>

namespace camera {

/// gst_init once per process; the error of the first attempt, if any.
const std::string& init_gstreamer();
/// "pipeline 'DESCRIPTION'", for errors.
std::string quoted(const std::string& description);
/// An ERROR or WARNING message as one line: "element: message (last line of the debug text)".
std::string message_text(GstMessage* message);
/// The pipeline `description` says; null with `error` ("pipeline '…' does not parse: …").
GstElement* parse_pipeline(const std::string& description, std::string& error);

}  // namespace camera
