#pragma once
// The onboard flight recorder (docs/recording.md): every message of the recorded
// ports, losslessly encoded by its record codec, into MCAP files. The stages only
// hand envelopes to TapChannel rings, as for the DDS taps; one low-priority thread
// encodes and writes. A slow disk fills the rings, which then drop and count (under
// the sim clock, where no deadline is real, the stages wait instead, so that a sim
// recording is complete); a failed write (disk full) ends the recording, not the run.

#include "engine.hpp"

#include <memory>
#include <optional>
#include <string>

namespace alight::detail {

/// Metadata record of every recording: what a replay needs to place its messages.
inline constexpr const char* kRunMetadata = "alight.run";
/// Metadata record at the end of the last file: where the run started and ended (the
/// start in alight.run is the clock before the stages started).
inline constexpr const char* kEndMetadata = "alight.end";
/// Message encoding of the recorded channels, and schema encoding of their layouts.
inline constexpr const char* kRecordEncoding = "alight.record.v1";
inline constexpr const char* kLayoutEncoding = "alight.layout";

class Recorder {
 public:
  /// Opens the first file. On failure nothing is attached and error() says why.
  Recorder(Engine& engine, ClockKind clock);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  const std::string& error() const;
  /// Attaches to the ports and starts the writing thread (after Engine::start_time is set).
  void start();
  /// After the stages stopped: writes what is left and where the run `started` (its
  /// first release) and `ended`, closes the file, detaches.
  void stop(Time started, Time ended);
  /// A timing event and its log line, from LogWriter::drain: written to the file's
  /// "alight/events" channel (JSON).
  void event(const Event& e, const std::string& line);

  /// The "recording" section of the report (JSON) and the summary's lines.
  std::string report_json() const;
  std::string summary_text() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The file a recording rolls over to: "flight.mcap" -> "flight-2.mcap" for index 2.
std::string rolled_file_name(const std::string& first, int index);

}  // namespace alight::detail
