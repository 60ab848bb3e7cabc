// A plugin built for another ABI version.
#include <alight/plugin.hpp>
extern "C" __attribute__((visibility("default"))) const alight_plugin_descriptor* alight_plugin_v1() {
  static const alight_plugin_descriptor d{ALIGHT_PLUGIN_MAGIC, ALIGHT_ABI_VERSION + 41, "bad_abi", "0", 0, nullptr};
  return &d;
}
