// Parameter values as text (a <param value=...> or a --set), parsed into each
// parameter type (param.hpp, param.cpp) with and without a declared range.
//
// Input: one byte choosing the type and its declaration, then the text.
// Checked beyond "no crash": a value accepted is shown (value_string) as text
// that reads back to the same value.

#include <alight/param.hpp>

#include <cstdlib>

namespace {

using alight::detail::ParamSlot;

template <class T>
void check(ParamSlot<T>& slot, std::string_view text) {
  (void)slot.range_string();
  (void)slot.default_string();
  if (slot.set(text)) return;
  const std::string shown = slot.value_string();
  ParamSlot<T> again = slot;
  if (again.set(shown) || again.value_string() != shown) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t choice = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  const bool bounded = choice & 0x80;
  switch (choice % 6) {
    case 0: {
      ParamSlot<bool> p("flag", false);
      check(p, text);
      break;
    }
    case 1: {
      ParamSlot<int> p("count", 3);
      if (bounded) p.min = -5, p.max = 1000;
      check(p, text);
      break;
    }
    case 2: {
      ParamSlot<int64_t> p("big", 0);
      if (bounded) p.choices = {0, 7, -1};
      check(p, text);
      break;
    }
    case 3: {
      ParamSlot<double> p("rate_hz", 1.5);
      if (bounded) p.min = 0.001, p.max = 1e6;
      check(p, text);
      break;
    }
    case 4: {
      ParamSlot<std::string> p("mode", "paper");
      if (bounded) p.choices = {"paper", "full"};
      check(p, text);
      break;
    }
    case 5: {
      ParamSlot<std::vector<double>> p("gains", {1, 2, 3});
      if (bounded) p.size = 3, p.min = -10, p.max = 10;
      check(p, text);
      break;
    }
  }
  return 0;
}
