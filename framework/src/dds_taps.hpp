#pragma once
// DDS taps: publishes the tapped ports, the timing monitor's statistics and its
// events while a graph runs (docs/ground.md). The stages only hand envelopes to
// TapChannel rings; one low-priority thread converts and writes. Fast DDS stays
// behind this interface.

#include "engine.hpp"

#include <memory>
#include <string>

namespace alight::detail {

struct DdsSettings {
  int domain = 0;
  std::string profile;  // see dds::ParticipantSetup
  double timing_hz = 1.0;
  ClockKind clock = ClockKind::kSim;
};

class DdsTaps {
 public:
  /// Creates the participant and writers and attaches the taps to their ports. On
  /// failure nothing is attached and warning() says why in one line.
  DdsTaps(Engine& engine, const DdsSettings& settings);
  ~DdsTaps();
  DdsTaps(const DdsTaps&) = delete;
  DdsTaps& operator=(const DdsTaps&) = delete;

  bool active() const;
  const std::string& warning() const;
  /// Starts the publishing thread (after Engine::start_time is set).
  void start();
  /// After the stages stopped: publishes what is left and the final statistics,
  /// joins the thread, detaches the taps.
  void stop();
  /// A timing event and its log line, from LogWriter::drain (one caller at a time).
  void event(const Event& e, const std::string& line);

  /// The "dds" section of the report (JSON) and the summary's lines.
  std::string report_json() const;
  std::string summary_text() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace alight::detail
