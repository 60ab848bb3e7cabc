#pragma once
// Graphs for the camera tests: a source stage's images to camtest.image_sink
// (which reports each frame's stamp, number and size and hashes the pixels).

#include "test_util.hpp"

#include <alight/runtime.hpp>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <ctime>
#include <string>
#include <vector>

namespace cameratest {

struct GraphRun {
  alight::RunResult result;
  nlohmann::json report;
  std::string err;                   ///< what the run wrote on stderr
  std::string problems;              ///< load problems, a line each
  int64_t begin_ns = 0, end_ns = 0;  ///< CLOCK_MONOTONIC around the run
};

inline int64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

/// `stages` (and connections) in a graph that loads the camera, vision and
/// camtest plugins.
inline std::string graph(const std::string& stages, double duration_s) {
  return "<graph name=\"camera\" duration_s=\"" + std::to_string(duration_s) +
         "\">\n"
         "<plugin_dir path=\"" SIM_CAMERA_TEST_PLUGIN_DIR
         "\"/>\n"
         "<plugin name=\"camera\"/><plugin name=\"vision\"/><plugin name=\"camtest\"/>\n" +
         stages + "</graph>\n";
}

/// A source stage of `type` with `params` (<param> elements), its images to a sink.
inline std::string source_to_sink(const std::string& type, const std::string& params,
                                  const std::string& attributes = "rate_hz=\"200\"") {
  return "<stage name=\"camera\" type=\"" + type + "\" " + attributes + ">" + params +
         "</stage>\n"
         "<stage name=\"sink\" type=\"camtest.image_sink\" trigger=\"image\"/>\n"
         "<connect from=\"camera.image\" to=\"sink.image\" queue=\"64\"/>\n";
}

inline std::string param(const std::string& name, const std::string& value) {
  return "<param name=\"" + name + "\" value=\"" + value + "\"/>";
}

/// Loads and runs `xml` quietly on `clock`; a graph that does not load gives
/// a run with its problems and no report.
inline GraphRun run_graph(const std::string& xml, alight::ClockKind clock,
                          std::vector<std::string> sets = {}, const std::string& log_dir = "") {
  GraphRun r;
  std::vector<alight::Problem> problems;
  auto g = testutil::load(xml, problems, std::move(sets));
  for (const auto& p : problems) r.problems += p.str() + "\n";
  if (!g) return r;
  testing::internal::CaptureStderr();
  r.begin_ns = monotonic_ns();
  r.result =
      g->run({.clock = clock, .log_dir = log_dir, .print_summary = false, .handle_signals = false});
  r.end_ns = monotonic_ns();
  r.err = testing::internal::GetCapturedStderr();
  if (!r.result.report_json.empty()) r.report = nlohmann::json::parse(r.result.report_json);
  return r;
}

inline std::vector<int64_t> stamps(const nlohmann::json& sink) {
  std::vector<int64_t> v;
  for (const auto& f : sink.at("frames")) v.push_back(f.at("stamp_ns"));
  return v;
}

inline std::vector<uint64_t> frame_numbers(const nlohmann::json& sink) {
  std::vector<uint64_t> v;
  for (const auto& f : sink.at("frames")) v.push_back(f.at("frame"));
  return v;
}

}  // namespace cameratest
