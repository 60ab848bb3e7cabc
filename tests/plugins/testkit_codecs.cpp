// Tap codecs for the testkit's messages: a plugin of codecs only, as a landing
// plugin would have one for its messages (alight/tap.hpp).

#include "testkit_messages.hpp"

#include "testkit_msgs/msg/Count.h"

#include <alight/record.hpp>
#include <alight/tap_cdr.hpp>

const char* testkit_schema(std::string_view name);

namespace {

bool to_dds(const testkit::Count& m, const alight_tap_context& ctx, testkit_msgs::msg::Count& out) {
  alight::fill_header(out.header(), ctx, m.header, "testkit");
  out.seq(m.header.seq);
  out.n(m.n);
  for (int i = 0; i < 4; ++i) out.payload()[i] = m.payload[i];
  return true;
}

}  // namespace

ALIGHT_PLUGIN_TAP_CODECS("testkit_codecs",
                         ALIGHT_TAP_CODEC(testkit::Count, "testkit_msgs::msg::Count",
                                          testkit_schema("testkit_msgs::msg::Count"),
                                          (&alight::cdr_codec<testkit::Count, testkit_msgs::msg::Count, &to_dds>)))

namespace testkit {

template <class Io>
void record_fields(Io& io, Count& m) {
  io(m.n, "n"), io(m.payload, "payload");
}

}  // namespace testkit

// testkit.Value has none: the tests of record validation need a type without one.
ALIGHT_PLUGIN_RECORD_CODECS("testkit_codecs", ALIGHT_RECORD_CODEC(testkit::Count))
