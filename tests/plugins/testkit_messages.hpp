#pragma once
// The testkit's message types, shared by its stages (testkit.cpp) and its tap codecs
// (testkit_codecs.cpp).

#include <alight/message.hpp>

#include <cstdint>

namespace testkit {

struct Count {
  static constexpr std::string_view kType = "testkit.Count";
  alight::Header header;
  uint64_t n = 0;
  double payload[4] = {};
};

/// A type with no tap codec, for the tests of tap validation.
struct Value {
  static constexpr std::string_view kType = "testkit.Value";
  alight::Header header;
  double v = 0;
};

}  // namespace testkit
