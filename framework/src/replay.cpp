#include "replay.hpp"

#include "plugin_registry.hpp"
#include "recorder.hpp"

#include <algorithm>
#include <map>

namespace alight {

namespace {

/// A number of a metadata record, or nullopt when missing or not a number.
std::optional<int64_t> metadata_number(const std::map<std::string, std::string>& values,
                                       const std::string& key) {
  auto it = values.find(key);
  if (it == values.end()) return std::nullopt;
  try {
    size_t used = 0;
    const int64_t v = std::stoll(it->second, &used);
    if (used != it->second.size()) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::string> read_file_into(const std::string& file, Recording::Impl& r) {
  mcap::Contents c;
  if (auto err = mcap::read(file, c)) return *err;
  for (std::string& w : c.warnings) r.warnings.push_back(std::move(w));
  auto run = c.metadata.find(detail::kRunMetadata);
  if (run == c.metadata.end())
    return "'" + file + "' is not an alight flight recording (it has no " +
           std::string(detail::kRunMetadata) +
           " metadata; recordings of DDS taps replay with alight-ground replay)";
  const auto start = metadata_number(run->second, "start_time_ns");
  const auto offset = metadata_number(run->second, "stamp_offset_ns");
  if (!start || !offset)
    return "'" + file + "': its " + std::string(detail::kRunMetadata) +
           " metadata lacks start_time_ns or stamp_offset_ns";
  const std::string clock = run->second.count("clock") ? run->second.at("clock") : "";
  if (r.files.size() > 1 && (*start != r.opened_ns || clock != r.clock))
    return "'" + file + "' is from another run than '" + r.files.front() + "'";
  r.opened_ns = r.start_time_ns = *start;
  r.clock = clock;
  if (auto end = c.metadata.find(detail::kEndMetadata); end != c.metadata.end()) {
    // The run's first release, known only once it ran: the start of alight.run is a little earlier.
    r.first_release_ns = metadata_number(end->second, "start_time_ns");
    r.end_ns = metadata_number(end->second, "end_time_ns");
  }
  std::map<uint16_t, size_t> channel_of;  // this file's channel ids -> r.channels
  for (const auto& [id, ch] : c.channels) {
    if (ch.message_encoding != detail::kRecordEncoding) continue;  // e.g. the timing events
    auto schema = c.schemas.find(ch.schema_id);
    if (schema == c.schemas.end() || schema->second.encoding != detail::kLayoutEncoding)
      return "'" + file + "': channel '" + ch.topic + "' has no layout schema";
    const std::string& topic = ch.topic;  // a structured binding, which clang 14 cannot capture
    auto same = std::find_if(r.channels.begin(), r.channels.end(),
                             [&](auto& k) { return k.port == topic; });
    if (same == r.channels.end()) {
      const auto source = ch.metadata.find("source");
      r.channels.push_back({ch.topic, schema->second.name, schema->second.data,
                            source != ch.metadata.end() && source->second == "true"});
      same = r.channels.end() - 1;
    } else if (same->layout != schema->second.data || same->type != schema->second.name) {
      return "'" + file + "': port '" + ch.topic + "' has another type or layout than in '" +
             r.files.front() + "'";
    }
    channel_of[id] = static_cast<size_t>(same - r.channels.begin());
  }
  for (mcap::Message& m : c.messages) {
    auto it = channel_of.find(m.channel_id);
    if (it == channel_of.end()) continue;
    r.messages.push_back(
        {static_cast<int64_t>(m.log_time) - *offset, it->second, std::move(m.data)});
  }
  return std::nullopt;
}

class Feed final : public detail::ReplayFeed {
 public:
  struct Item {
    const Recording::Impl::Message* message;
    detail::OutputPortImpl* port;
    const alight_record_codec* codec;
  };
  Feed(std::vector<Item> items, int64_t shift_ns, std::vector<std::string> files)
      : items_(std::move(items)), shift_ns_(shift_ns), files_(std::move(files)) {}

  bool peek(int64_t& t_ns, detail::StageRuntime*& stage) const override {
    if (next_ >= items_.size()) return false;
    t_ns = items_[next_].message->t_ns;
    stage = items_[next_].port->stage;
    return true;
  }

  std::optional<std::string> send_next() override {
    const Item& item = items_[next_++];
    const std::string& data = item.message->data;
    if (item.codec->send(reinterpret_cast<const unsigned char*>(data.data()), data.size(),
                         shift_ns_, item.port))
      return std::nullopt;
    return "replay of " + files_.front() + ": message " + std::to_string(next_) + " (port " +
           item.port->stage->name + "." + item.port->name + ") does not decode as " +
           item.codec->message_type;
  }

 private:
  std::vector<Item> items_;
  size_t next_ = 0;
  int64_t shift_ns_;
  std::vector<std::string> files_;
};

}  // namespace

Recording::Recording() : impl_(std::make_unique<Impl>()) {}
Recording::~Recording() = default;

std::shared_ptr<const Recording> Recording::open(const std::vector<std::string>& files,
                                                 std::string& error) {
  std::shared_ptr<Recording> r(new Recording());
  if (files.empty()) {
    error = "no recording given";
    return nullptr;
  }
  for (const std::string& f : files) {
    r->impl_->files.push_back(f);
    if (auto err = read_file_into(f, *r->impl_)) {
      error = *err;
      return nullptr;
    }
  }
  if (r->impl_->channels.empty()) {
    error = "'" + files.front() + "' has no recorded ports";
    return nullptr;
  }
  // From the run's clock to the replay's, which starts at 0.
  Impl& i = *r->impl_;
  if (i.first_release_ns) i.start_time_ns = *i.first_release_ns;
  if (i.end_ns) *i.end_ns -= i.start_time_ns;
  for (auto& m : i.messages) m.t_ns = std::max<int64_t>(m.t_ns - i.start_time_ns, 0);
  std::stable_sort(i.messages.begin(), i.messages.end(),
                   [](auto& a, auto& b) { return a.t_ns < b.t_ns; });
  return r;
}

std::vector<std::pair<std::string, std::string>> Recording::ports(
    const std::vector<std::string>& stages) const {
  std::vector<std::pair<std::string, std::string>> v;
  for (const auto& c : impl_->channels) {
    const std::string stage = c.port.substr(0, c.port.find('.'));
    const bool chosen =
        stages.empty() ? c.source : std::find(stages.begin(), stages.end(), stage) != stages.end();
    if (chosen) v.emplace_back(c.port, c.type);
  }
  return v;
}

const std::vector<std::string>& Recording::warnings() const {
  return impl_->warnings;
}

double Recording::duration_s() const {
  if (impl_->end_ns) return static_cast<double>(*impl_->end_ns) * 1e-9;
  return impl_->messages.empty() ? 0.0 : static_cast<double>(impl_->messages.back().t_ns) * 1e-9;
}

namespace detail {

std::unique_ptr<ReplayFeed> make_replay_feed(Engine& engine, const Recording& recording,
                                             std::string& error) {
  const Recording::Impl& r = recording.impl();
  std::vector<OutputPortImpl*> port_of(r.channels.size(), nullptr);
  std::vector<const alight_record_codec*> codec_of(r.channels.size(), nullptr);
  for (size_t i = 0; i < r.channels.size(); ++i) {
    const auto& ch = r.channels[i];
    const size_t dot = ch.port.find('.');
    StageRuntime* st =
        dot == std::string::npos ? nullptr : engine.find_stage(ch.port.substr(0, dot));
    OutputPortImpl* out =
        st && st->replayed ? st->spec.find_output(ch.port.substr(dot + 1)) : nullptr;
    if (!out) continue;  // the edited graph has no such stage: its messages have no reader
    auto codec = PluginRegistry::instance().find_record_codec(ch.type);
    if (!codec) {
      error = "'" + r.files.front() + "': port '" + ch.port + "' carries '" + ch.type +
              "', which no plugin can read";
      return nullptr;
    }
    if (ch.layout != codec->codec->layout) {
      error = "'" + r.files.front() + "': port '" + ch.port +
              "' was recorded with another layout of " + ch.type +
              " than this build's, and is not replayed rather than misread (replay it with the "
              "build that recorded "
              "it).\n  recorded:   " +
              ch.layout + "\n  this build: " + codec->codec->layout;
      return nullptr;
    }
    port_of[i] = out;
    codec_of[i] = codec->codec;
  }
  std::vector<Feed::Item> items;
  items.reserve(r.messages.size());
  for (const auto& m : r.messages)
    if (port_of[m.channel]) items.push_back({&m, port_of[m.channel], codec_of[m.channel]});
  return std::make_unique<Feed>(std::move(items), r.start_time_ns, r.files);
}

}  // namespace detail
}  // namespace alight
