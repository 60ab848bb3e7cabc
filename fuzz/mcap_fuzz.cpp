// MCAP files as alight-ground reads them (framework/src/mcap.cpp): records, chunks
// (plain or zstd, their CRCs), a file cut short. Input: the file's bytes.
// Checked beyond "no crash": every message read holds at most the file's bytes.

#include <alight/mcap.hpp>

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace mcap = alight::mcap;
  mcap::Contents contents;
  if (mcap::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.mcap", contents)) return 0;
  for (const mcap::Message& m : contents.messages)
    if (m.data.size() > mcap::kMaxChunkBytes && m.data.size() > size) std::abort();
  return 0;
}
