#include "gst_test_util.hpp"

#include <gst/gst.h>

namespace gsttest {

std::string run_to_end(const std::string& pipeline, double timeout_s) {
  if (!gst_is_initialized()) gst_init(nullptr, nullptr);
  GError* err = nullptr;
  GstElement* element = gst_parse_launch(pipeline.c_str(), &err);
  if (err) {
    std::string message = err->message;
    g_error_free(err);
    if (element) gst_object_unref(element);
    return "does not parse: " + message;
  }
  gst_element_set_state(element, GST_STATE_PLAYING);
  GstBus* bus = gst_element_get_bus(element);
  GstMessage* message =
      gst_bus_timed_pop_filtered(bus, static_cast<GstClockTime>(timeout_s * GST_SECOND),
                                 static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  std::string result = message ? "" : "timed out";
  if (message && GST_MESSAGE_TYPE(message) == GST_MESSAGE_ERROR) {
    GError* error = nullptr;
    gst_message_parse_error(message, &error, nullptr);
    result = error ? error->message : "error";
    if (error) g_error_free(error);
  }
  if (message) gst_message_unref(message);
  gst_object_unref(bus);
  gst_element_set_state(element, GST_STATE_NULL);
  gst_object_unref(element);
  return result;
}

}  // namespace gsttest
