// The version is set once, in the top-level CMakeLists.txt's project(... VERSION), and
// reaches the programs, the run report and the MCAP files from there: each is held to the
// version CMake configured (ALIGHT_PROJECT_VERSION), not to a second copy of it.

#include "../framework/test_util.hpp"

#include <alight/mcap.hpp>

#include <alight/plugin.hpp>
#include <alight/version.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace {

const std::string kVersion = ALIGHT_PROJECT_VERSION;

}  // namespace

TEST(Version, TheGeneratedHeaderIsTheProjectVersion) {
  EXPECT_EQ(std::string(ALIGHT_VERSION), kVersion);
  EXPECT_EQ(std::to_string(ALIGHT_VERSION_MAJOR) + "." + std::to_string(ALIGHT_VERSION_MINOR) + "." +
                std::to_string(ALIGHT_VERSION_PATCH),
            kVersion);
}

TEST(Version, AlightSaysTheProjectVersionAndItsPluginAbi) {
  const auto r = testutil::run_command(std::string(ALIGHT_BIN) + " --version");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "alight " + kVersion + " (plugin ABI " + std::to_string(ALIGHT_ABI_VERSION) + ")\n");
}

TEST(Version, AlightGroundSaysTheProjectVersion) {
  const auto r = testutil::run_command(std::string(ALIGHT_GROUND_BIN) + " --version");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "alight-ground " + kVersion + "\n");
}

TEST(Version, TheRunReportNamesTheAlightThatWroteIt) {
  const std::string dir = testutil::temp_dir();
  testutil::write_file(dir + "/g.xml", testutil::graph("<plugin_dir path=\"" ALIGHT_TEST_PLUGIN_DIR "\"/>\n"
                                                       "<stage name=\"a\" type=\"testkit.counter\" rate_hz=\"100\"/>",
                                                       "name=\"version\" clock=\"sim\""));
  const auto r = testutil::run_command(std::string(ALIGHT_BIN) + " run " + dir + "/g.xml --duration 0.1 -q --report " +
                                       dir + "/report.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(testutil::read_file(dir + "/report.json"));
  EXPECT_EQ(report.value("version", ""), kVersion);
}

TEST(Version, McapFilesNameTheirWriterWithItsVersion) {
  namespace mcap = alight::mcap;
  const std::string file = testutil::temp_dir() + "/v.mcap";
  mcap::Writer w;
  ASSERT_FALSE(w.open(file));
  ASSERT_FALSE(w.close());
  mcap::Contents c;
  ASSERT_FALSE(mcap::read(file, c));
  EXPECT_EQ(c.library, "alight-ground " + kVersion);
  EXPECT_EQ(c.profile, "") << "the default profile stays MCAP's empty one";
}
