#include "gst_common.hpp"

#include <mutex>

namespace camera {

const std::string& init_gstreamer() {
  static std::once_flag once;
  static std::string error;
  std::call_once(once, [] {
    GError* err = nullptr;
    if (!gst_init_check(nullptr, nullptr, &err)) {
      error =
          std::string("GStreamer does not initialise: ") + (err ? err->message : "no reason given");
      if (err) g_error_free(err);
    }
  });
  return error;
}

std::string quoted(const std::string& description) {
  return "pipeline '" + description + "'";
}

std::string message_text(GstMessage* message) {
  GError* err = nullptr;
  gchar* debug = nullptr;
  if (GST_MESSAGE_TYPE(message) == GST_MESSAGE_ERROR)
    gst_message_parse_error(message, &err, &debug);
  else
    gst_message_parse_warning(message, &err, &debug);
  std::string text = GST_MESSAGE_SRC_NAME(message) ? GST_MESSAGE_SRC_NAME(message) : "pipeline";
  text += ": ";
  text += err ? err->message : "unknown error";
  if (debug) {
    std::string detail(debug);
    const size_t newline = detail.find_last_of('\n');
    if (newline != std::string::npos) detail = detail.substr(newline + 1);
    if (!detail.empty()) text += " (" + detail + ")";
  }
  if (err) g_error_free(err);
  g_free(debug);
  return text;
}

GstElement* parse_pipeline(const std::string& description, std::string& error) {
  GError* err = nullptr;
  GstElement* element =
      gst_parse_launch_full(description.c_str(), nullptr, GST_PARSE_FLAG_FATAL_ERRORS, &err);
  if (err) {
    error = quoted(description) + " does not parse: " + err->message;
    g_error_free(err);
    if (element) gst_object_unref(element);
    return nullptr;
  }
  if (!element) error = quoted(description) + " does not parse";
  return element;
}

}  // namespace camera
