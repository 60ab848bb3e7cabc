#pragma once
// A pan/tilt driver stage in a real-time graph for the gimbal tests: a
// command source → the driver → a state sink.

#include <alight/runtime.hpp>

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace gimbal::test {

/// The graph: gimbaltest.command (pan_deg, tilt_deg at 20 Hz) → `driver` named
/// "ptu" with `params` (and `stage_attributes`) → gimbaltest.sink.
inline std::string driver_graph(const std::string& driver, const std::string& params, double pan_deg,
                                double tilt_deg, const std::string& stage_attributes = "rate_hz=\"50\"",
                                const std::string& command_params = "") {
  return "<graph name=\"gimbal_test\" clock=\"realtime\">\n"
         "<plugin name=\"gimbal\"/>\n<plugin name=\"gimbaltest\"/>\n"
         "<stage name=\"control\" type=\"gimbaltest.command\" rate_hz=\"20\">"
         "<param name=\"pan_deg\" value=\"" + std::to_string(pan_deg) + "\"/>"
         "<param name=\"tilt_deg\" value=\"" + std::to_string(tilt_deg) + "\"/>" + command_params + "</stage>\n"
         "<stage name=\"ptu\" type=\"" + driver + "\" " + stage_attributes + ">" + params + "</stage>\n"
         "<stage name=\"sink\" type=\"gimbaltest.sink\" trigger=\"state\"/>\n"
         "<connect from=\"control.command\" to=\"ptu.command\"/>\n"
         "<connect from=\"ptu.state\" to=\"sink.state\" queue=\"64\"/>\n"
         "</graph>\n";
}

inline std::unique_ptr<alight::Graph> load(const std::string& xml, std::string& problems_text) {
  alight::LoadOptions options;
  options.plugin_dirs = {GIMBAL_TEST_PLUGIN_DIR, ALIGHT_PLUGIN_DIR};
  options.default_plugin_dirs = false;
  std::vector<alight::Problem> problems;
  auto graph = alight::Graph::load_string(xml, "gimbal_test.xml", options, problems);
  for (const auto& p : problems) problems_text += p.str() + "\n";
  return graph;
}

inline alight::RunResult run(alight::Graph& graph, double duration_s) {
  return graph.run({.duration_s = duration_s,
                    .print_summary = false,
                    .realtime_priorities = false,
                    .handle_signals = false,
                    .dds = false});
}

/// What a graph of `driver` with `params` says when it cannot start: its
/// stderr (the run must end with kExitInvalid), or the load's problems.
inline std::string failed_start(const std::string& driver, const std::string& params) {
  std::string problems;
  auto graph = load(driver_graph(driver, params, 0, 0), problems);
  if (!graph) return problems;
  testing::internal::CaptureStderr();
  EXPECT_EQ(run(*graph, 0.2).exit_code, alight::kExitInvalid);
  return testing::internal::GetCapturedStderr();
}

}  // namespace gimbal::test
