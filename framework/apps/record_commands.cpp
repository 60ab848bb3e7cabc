// `alight replay`, `alight diff` and `alight recover`: what a flight-test engineer does
// with a flight recording after the flight (docs/recording.md).

#include <alight/mcap.hpp>
#include <alight/runtime.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace alight::app {

namespace {

constexpr const char* kRecordEncoding =
    "alight.record.v1";  // as the recorder writes (recorder.hpp)
constexpr const char* kHeaderLayout = "header.v1";
constexpr size_t kHeaderBytes = 8 + 8 + 4 * (4 + 8);  // stamp, seq, origins (alight/record.hpp)

// ---- A recording's messages as numbers, from their layout alone ----------------------------

/// One field of a layout: "f64[3x1] p_n", "vec<u8> pixels", "enum<i32> mode".
struct Field {
  std::string name;
  char kind = 'f';        // f(loat), i(nt), u(nsigned), b(ool)
  size_t size = 8;        // bytes of one element
  size_t count = 1;       // elements of a fixed field
  bool variable = false;  // vec<..> or str: a u64 count first
};

std::optional<Field> parse_field(const std::string& text) {
  const size_t space = text.rfind(' ');
  if (space == std::string::npos) return std::nullopt;
  Field f;
  f.name = text.substr(space + 1);
  std::string type = text.substr(0, space);
  if (type == "str") type = "vec<i8>";
  if (type.rfind("vec<", 0) == 0 || type.rfind("enum<", 0) == 0) {
    f.variable = type[0] == 'v';
    type = type.substr(type.find('<') + 1, type.size() - type.find('<') - 2);
  }
  if (size_t bracket = type.find('['); bracket != std::string::npos) {
    size_t x = type.find('x', bracket);
    const size_t rows = std::stoul(type.substr(bracket + 1));
    const size_t cols = x == std::string::npos ? 1 : std::stoul(type.substr(x + 1));
    f.count = rows * cols;
    type = type.substr(0, bracket);
  }
  if (type == "bool")
    f.kind = 'b', f.size = 1;
  else if (type.size() >= 2 && (type[0] == 'f' || type[0] == 'i' || type[0] == 'u'))
    f.kind = type[0], f.size = std::stoul(type.substr(1)) / 8;
  else
    return std::nullopt;
  return f;
}

std::vector<Field> parse_layout(const std::string& layout) {
  std::vector<Field> fields;
  size_t at = layout.find(';');
  while (at != std::string::npos) {
    const size_t next = layout.find(';', at + 1);
    const std::string part =
        layout.substr(at + 2, next == std::string::npos ? std::string::npos : next - at - 2);
    if (auto f = parse_field(part)) fields.push_back(*f);
    at = next;
  }
  return fields;
}

double number_at(const unsigned char* p, const Field& f) {
  auto get = [p]<class T>(T) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  switch (f.kind) {
    case 'b':
      return *p ? 1.0 : 0.0;
    case 'f':
      return f.size == 4 ? get(float{}) : get(double{});
    case 'i':
      return f.size == 1   ? get(int8_t{})
             : f.size == 2 ? get(int16_t{})
             : f.size == 4 ? get(int32_t{})
                           : get(int64_t{});
    default:
      return f.size == 1   ? get(uint8_t{})
             : f.size == 2 ? get(uint16_t{})
             : f.size == 4 ? get(uint32_t{})
                           : get(uint64_t{});
  }
}

/// The fixed fields' numbers ("p_n[0]" ...) of one message; variable fields count as
/// their length ("pixels.size"). Empty when the bytes do not fit the layout.
std::vector<std::pair<std::string, double>> numbers(const std::vector<Field>& fields,
                                                    const std::string& data) {
  std::vector<std::pair<std::string, double>> out;
  const auto* p = reinterpret_cast<const unsigned char*>(data.data());
  size_t left = data.size();
  if (left < kHeaderBytes) return {};
  int64_t stamp;
  std::memcpy(&stamp, p, sizeof stamp);
  out.emplace_back("header.stamp_s", stamp * 1e-9);
  p += kHeaderBytes, left -= kHeaderBytes;
  for (const Field& f : fields) {
    size_t n = f.count;
    if (f.variable) {
      uint64_t count;
      if (left < sizeof count) return {};
      std::memcpy(&count, p, sizeof count);
      p += sizeof count, left -= sizeof count;
      if (count > left / f.size) return {};
      out.emplace_back(f.name + ".size", static_cast<double>(count));
      p += count * f.size, left -= count * f.size;
      continue;
    }
    if (n * f.size > left) return {};
    for (size_t i = 0; i < n; ++i)
      out.emplace_back(n == 1 ? f.name : f.name + "[" + std::to_string(i) + "]",
                       number_at(p + i * f.size, f));
    p += n * f.size, left -= n * f.size;
  }
  return out;
}

struct Topic {
  std::string type, layout;
  std::vector<const mcap::Message*> messages;
};

std::optional<std::string> read_topics(const std::string& file, mcap::Contents& contents,
                                       std::map<std::string, Topic>& topics) {
  if (auto err = mcap::read(file, contents)) return *err;
  for (const std::string& w : contents.warnings)
    std::fprintf(stderr, "alight diff: note: %s\n", w.c_str());
  std::map<uint16_t, Topic*> by_id;
  for (const auto& [id, ch] : contents.channels) {
    if (ch.message_encoding != kRecordEncoding) continue;
    Topic& t = topics[ch.topic];
    auto schema = contents.schemas.find(ch.schema_id);
    if (schema != contents.schemas.end())
      t.type = schema->second.name, t.layout = schema->second.data;
    if (t.layout.rfind(kHeaderLayout, 0) != 0)
      return "'" + file + "': topic '" + ch.topic + "' has an unknown header layout";
    by_id[id] = &t;
  }
  if (by_id.empty())
    return "'" + file + "' is not an alight flight recording (no " + std::string(kRecordEncoding) +
           " channels)";
  for (const mcap::Message& m : contents.messages)
    if (auto it = by_id.find(m.channel_id); it != by_id.end()) it->second->messages.push_back(&m);
  return std::nullopt;
}

struct Stats {
  double sum_a = 0, sum_b = 0, max_abs_diff = 0;
  size_t n = 0;
};

/// What changed in one topic, as JSON.
nlohmann::ordered_json compare_topic(const Topic* a, const Topic* b) {
  nlohmann::ordered_json j;
  j["type"] = a ? a->type : b->type;
  j["count_a"] = a ? a->messages.size() : 0;
  j["count_b"] = b ? b->messages.size() : 0;
  if (!a || !b) return j;
  if (a->layout != b->layout) {
    j["layout_differs"] = true;
    return j;
  }
  const std::vector<Field> fields = parse_layout(a->layout);
  const size_t n = std::min(a->messages.size(), b->messages.size());
  size_t identical = 0;
  std::optional<size_t> first;
  std::map<std::string, Stats> stats;
  std::vector<std::string> order;
  for (size_t i = 0; i < n; ++i) {
    const std::string& da = a->messages[i]->data;
    const std::string& db = b->messages[i]->data;
    if (da == db)
      ++identical;
    else if (!first)
      first = i;
    auto na = numbers(fields, da), nb = numbers(fields, db);
    if (na.size() != nb.size()) continue;
    for (size_t k = 0; k < na.size(); ++k) {
      auto [it, added] = stats.try_emplace(na[k].first);
      if (added) order.push_back(na[k].first);
      Stats& s = it->second;
      s.sum_a += na[k].second, s.sum_b += nb[k].second, ++s.n;
      const double d = std::fabs(na[k].second - nb[k].second);
      if (d > s.max_abs_diff || std::isnan(d)) s.max_abs_diff = d;
    }
  }
  j["identical"] = identical;
  if (first) {
    nlohmann::ordered_json f;
    f["index"] = *first;
    auto na = numbers(fields, a->messages[*first]->data),
         nb = numbers(fields, b->messages[*first]->data);
    for (size_t k = 0; k < na.size() && k < nb.size(); ++k)
      if (na[k].second != nb[k].second && !(std::isnan(na[k].second) && std::isnan(nb[k].second))) {
        f["field"] = na[k].first, f["a"] = na[k].second, f["b"] = nb[k].second;
        break;
      }
    if (!na.empty()) f["stamp_s_a"] = na[0].second;
    j["first_difference"] = f;
  }
  nlohmann::ordered_json fs = nlohmann::ordered_json::array();
  for (const std::string& name : order) {
    const Stats& s = stats[name];
    if (name == "header.stamp_s" || s.n == 0) continue;
    fs.push_back({{"field", name},
                  {"mean_a", s.sum_a / s.n},
                  {"mean_b", s.sum_b / s.n},
                  {"max_abs_diff", s.max_abs_diff}});
  }
  j["fields"] = fs;
  return j;
}

bool topic_same(const nlohmann::ordered_json& t) {
  return t["count_a"] == t["count_b"] &&
         t.value("identical", size_t{0}) == t["count_a"].get<size_t>() &&
         !t.contains("layout_differs");
}

void print_topic(const std::string& name, const nlohmann::ordered_json& t) {
  std::printf("%s (%s): %zu vs %zu messages", name.c_str(), t["type"].get<std::string>().c_str(),
              t["count_a"].get<size_t>(), t["count_b"].get<size_t>());
  if (t.contains("layout_differs")) {
    std::printf(", recorded with different layouts\n");
    return;
  }
  if (!t.contains("identical")) {
    std::printf(", only in %s\n", t["count_a"].get<size_t>() ? "A" : "B");
    return;
  }
  std::printf(", %zu identical\n", t["identical"].get<size_t>());
  if (t.contains("first_difference")) {
    const auto& f = t["first_difference"];
    std::printf("  first difference: message %zu", f["index"].get<size_t>());
    if (f.contains("stamp_s_a")) std::printf(" (stamp %.6f s)", f["stamp_s_a"].get<double>());
    if (f.contains("field"))
      std::printf(", %s: %.9g vs %.9g", f["field"].get<std::string>().c_str(), f["a"].get<double>(),
                  f["b"].get<double>());
    std::printf("\n");
    std::printf("  %-28s %14s %14s %14s\n", "field", "mean A", "mean B", "max |A-B|");
    for (const auto& fs : t["fields"])
      if (fs["max_abs_diff"].is_number() && fs["max_abs_diff"].get<double>() != 0)
        std::printf("  %-28s %14.6g %14.6g %14.6g\n", fs["field"].get<std::string>().c_str(),
                    fs["mean_a"].get<double>(), fs["mean_b"].get<double>(),
                    fs["max_abs_diff"].get<double>());
  }
}

}  // namespace

int diff_command(const std::string& file_a, const std::string& file_b,
                 const std::string& json_file) {
  mcap::Contents ca, cb;
  std::map<std::string, Topic> a, b;
  for (auto [file, contents, topics] : {std::tuple{&file_a, &ca, &a}, std::tuple{&file_b, &cb, &b}})
    if (auto err = read_topics(*file, *contents, *topics)) {
      std::fprintf(stderr, "alight diff: %s\n", err->c_str());
      return 2;
    }
  std::vector<std::string> names;
  for (auto& [name, t] : a) names.push_back(name);
  for (auto& [name, t] : b)
    if (!a.count(name)) names.push_back(name);
  nlohmann::ordered_json report;
  report["a"] = file_a, report["b"] = file_b;
  bool same = true;
  for (const std::string& name : names) {
    auto ia = a.find(name), ib = b.find(name);
    auto t =
        compare_topic(ia == a.end() ? nullptr : &ia->second, ib == b.end() ? nullptr : &ib->second);
    same = same && topic_same(t);
    print_topic(name, t);
    report["topics"][name] = t;
  }
  report["identical"] = same;
  std::printf("%s\n", same ? "the recordings are identical in every recorded message"
                           : "the recordings differ");
  if (!json_file.empty()) {
    std::ofstream out(json_file);
    out << report.dump(2) << "\n";
    if (!out) {
      std::fprintf(stderr, "alight diff: cannot write '%s'\n", json_file.c_str());
      return 2;
    }
  }
  return same ? 0 : 1;
}

int recover_command(const std::string& in, const std::string& out) {
  mcap::Contents c;
  if (auto err = mcap::read(in, c)) {
    std::fprintf(stderr, "alight recover: %s\n", err->c_str());
    return 1;
  }
  for (const std::string& w : c.warnings)
    std::fprintf(stderr, "alight recover: note: %s\n", w.c_str());
  mcap::Writer w;
  if (auto err = w.open(out, "zstd", c.profile, 1 << 20, c.library)) {
    std::fprintf(stderr, "alight recover: %s\n", err->c_str());
    return 1;
  }
  for (const auto& [name, values] : c.metadata) w.add_metadata(name, values);
  std::map<uint16_t, uint16_t> schema_ids, channel_ids;
  for (const auto& [id, s] : c.schemas) schema_ids[id] = w.add_schema(s.name, s.encoding, s.data);
  for (const auto& [id, ch] : c.channels)
    channel_ids[id] = w.add_channel(schema_ids.count(ch.schema_id) ? schema_ids[ch.schema_id] : 0,
                                    ch.topic, ch.message_encoding, ch.metadata);
  for (mcap::Message m : c.messages) {
    m.channel_id = channel_ids[m.channel_id];
    w.write(m);
  }
  if (auto err = w.close()) {
    std::fprintf(stderr, "alight recover: %s\n", err->c_str());
    return 1;
  }
  std::printf("%s: %zu messages recovered into %s\n", in.c_str(), c.messages.size(), out.c_str());
  return 0;
}

}  // namespace alight::app
