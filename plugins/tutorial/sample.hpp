#pragma once
#include <alight/message.hpp>

namespace tutorial {

/// One sample of a scalar signal.
struct Sample {
  static constexpr std::string_view kType = "tutorial.Sample";
  alight::Header header;
  double value = 0;  ///< signal value [V]
};

}  // namespace tutorial
