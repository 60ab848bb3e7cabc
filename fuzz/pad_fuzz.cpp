// Pad files (landing/src/pad.cpp): the XML, its numbers and the checks
// of the discs' layout and codes. Input: the file's text.
// Checked beyond "no crash": a pad accepted keeps the limits Pad documents.

#include <landing/pad.hpp>

#include <cmath>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string error;
  const auto pad = landing::Pad::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz.xml", error);
  if (!pad) return 0;
  if (pad->triplets().empty() || pad->triplets().size() > landing::Pad::kMaxTriplets) std::abort();
  if (!(pad->size() > 0 && pad->size() <= landing::Pad::kMaxSize)) std::abort();
  if (!std::isfinite(pad->extent())) std::abort();
  for (const landing::PadDisc& d : pad->discs())
    if (!(d.radius > 0) || d.inner_radius < 0 || d.inner_radius >= d.radius) std::abort();
  return 0;
}
