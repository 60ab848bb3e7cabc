// The OMG IDL reader of alight-ground (ground/idl.cpp) and its CDR decoder on
// the types it read.
//
// Input: IDL text; after a NUL byte, the name of a struct it defines
// ("pkg::msg::T"); after another, a CDR sample (with its encapsulation
// header) to decode as that struct.

#include "fuzz_util.hpp"

#include "idl.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string_view> parts = alight::fuzz::split_at_nul(data, size);
  alight::ground::IdlSchema schema;
  if (schema.parse(std::string(parts[0]))) return 0;
  if (parts.size() < 3) return 0;
  const std::string root(parts[1]);
  // The sample: the rest of the input, NUL bytes and all.
  const size_t at = static_cast<size_t>(parts[2].data() - reinterpret_cast<const char*>(data));
  try {
    (void)schema.decode(root, data + at, size - at);
  } catch (const std::runtime_error&) {
  }
  (void)schema.stamp_ns(root, data + at, size - at);
  return 0;
}
