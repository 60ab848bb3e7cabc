// ptu.control drives either pan/tilt driver unchanged: the main graph with its
// simulated unit swapped for gimbal.mavlink or gimbal.flir_ptu loads and
// validates (the same ports, the same message types).

#include <alight/runtime.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

TEST(GimbalDrivers, PtuControlDrivesEitherUnchanged) {
  // The main graph with its simulated pan/tilt unit swapped for each driver:
  // the same ports and message types, so ptu.control, the camera and the
  // vision read and command it as they did (the graph loads and validates).
  std::ifstream in(std::string(ALIGHT_SOURCE_DIR) + "/graphs/sim_landing.xml");
  const std::string xml((std::istreambuf_iterator<char>(in)), {});
  const std::string sim = "type=\"sim.ptu\"";
  ASSERT_NE(xml.find(sim), std::string::npos);
  for (const std::string driver : {"gimbal.mavlink", "gimbal.flir_ptu"}) {
    std::string swapped = xml;
    swapped.replace(swapped.find(sim), sim.size(), "type=\"" + driver + "\"");
    alight::LoadOptions options;
    options.plugin_dirs = {ALIGHT_PLUGIN_DIR};
    options.default_plugin_dirs = false;
    std::vector<alight::Problem> problems;
    const auto graph = alight::Graph::load_string(swapped, ALIGHT_SOURCE_DIR "/graphs/sim_landing.xml", options, problems);
    std::string text;
    for (const auto& p : problems) text += p.str() + "\n";
    EXPECT_TRUE(graph) << driver << ":\n" << text;
    EXPECT_TRUE(problems.empty()) << driver << ":\n" << text;
  }
}

}  // namespace
