#pragma once
// What the monitor writes: the deadline log (JSON Lines), the summary table on
// stdout and the JSON report.

#include "engine.hpp"

#include <array>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace alight::detail {

/// Drains the stages' event rings into `<dir>/deadline.jsonl`, one event a line,
/// flushed after every batch. With no folder it drains and discards, so that
/// rings never fill. Single consumer: drain() is serialised.
///
/// A stage that misses every deadline must not fill the disk: of each stage's
/// events of one kind the first kLinesPerKind are written, the rest counted;
/// a "limit" line says where that began, and write_stop() writes each count
/// ("suppressed"). on_event still sees every event.
class LogWriter {
 public:
  LogWriter(Engine& engine, const std::string& dir);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  /// Empty when the log opened (or none was asked for).
  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }

  void write_start(const std::string& clock);
  /// Writes what is pending, sorted by time; returns how many events.
  size_t drain();
  void write_stop(int64_t now_ns, const std::string& reason);
  /// How many events were counted but not written (all stages and kinds).
  uint64_t suppressed() const;
  static constexpr uint64_t kLinesPerKind = 1000;
  /// Drains every `interval` on a background thread (realtime runs).
  void start_thread(Duration interval);
  void stop_thread();
  /// Called by drain() for every event, in time order, with its log line (e.g. to
  /// publish it on DDS). Set before the run.
  std::function<void(const Event&, const std::string& line)> on_event;

 private:
  void line(const std::string& text);
  std::string format(const Event& e) const;
  std::string relative(int64_t ns) const;

  Engine& engine_;
  FILE* file_ = nullptr;
  std::string path_;
  std::string error_;
  std::vector<uint64_t> lost_reported_;
  static constexpr size_t kKinds = static_cast<size_t>(EventKind::kDisabled) + 1;
  std::vector<std::array<uint64_t, kKinds>> written_, suppressed_;  // by stage, by kind
  std::vector<Event> batch_;
  std::mutex drain_mutex_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

/// How a run went, for the summary and the report.
struct RunFacts {
  std::string clock;
  double duration_s = 0;
  std::string stop_reason;
  int exit_code = 0;
  std::vector<std::pair<std::string, std::string>> sections;  // from Stage::report()
  std::vector<std::string> texts;
};

/// The clock time [ns] an event happened at.
int64_t event_time(const Event& e);

std::string build_report(const Engine& engine, const RunFacts& facts);
void print_summary(FILE* out, const Engine& engine, const RunFacts& facts);

}  // namespace alight::detail
