// The plugin loader names what is wrong with a plugin, for each way it can be wrong.

#include "plugin_registry.hpp"
#include "test_util.hpp"

#include <alight/version.hpp>

#include <gtest/gtest.h>

#include <filesystem>

namespace {

using alight::detail::PluginRegistry;

std::string load_error(const std::string& file) {
  auto err = PluginRegistry::instance().load_file(std::string(ALIGHT_BAD_PLUGIN_DIR) + "/" + file);
  return err ? *err : "";
}

TEST(PluginLoader, MissingFile) {
  EXPECT_NE(load_error("nope.so").find("plugin file '" ALIGHT_BAD_PLUGIN_DIR "/nope.so' not found"), std::string::npos);
}

TEST(PluginLoader, NotASharedLibrary) {
  std::string dir = testutil::temp_dir();
  testutil::write_file(dir + "/text.so", "this is not ELF\n");
  auto err = PluginRegistry::instance().load_file(dir + "/text.so");
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("is not a shared library"), std::string::npos) << *err;
}

// The first 5000 bytes of a real plugin: dlopen would map segments past the
// end of the file and die of SIGBUS; the loader refuses it, naming it.
TEST(PluginLoader, ATruncatedLibraryIsRefusedWithItsPath) {
  const std::string dir = testutil::temp_dir();
  const std::string whole = testutil::read_file(ALIGHT_TEST_PLUGIN_DIR "/testkit.so");
  ASSERT_GT(whole.size(), 5000u);
  testutil::write_file(dir + "/cut.so", whole.substr(0, 5000));
  auto err = PluginRegistry::instance().load_file(dir + "/cut.so");
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("'" + dir + "/cut.so' is not a shared library (truncated: "), std::string::npos) << *err;
  EXPECT_NE(err->find("(truncated: the file has 5000 bytes, "), std::string::npos) << *err;

  // The commands that scan a folder say so and go on.
  auto r = testutil::run_command(std::string(ALIGHT_BIN) + " plugins --plugin-dir " + dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(dir + "/cut.so' is not a shared library (truncated"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(PluginLoader, NotAnAlightPlugin) {
  std::string err = load_error("no_descriptor.so");
  EXPECT_NE(err.find("is not an alight plugin (it does not export alight_plugin_v1"), std::string::npos) << err;
}

TEST(PluginLoader, AbiMismatch) {
  std::string err = load_error("bad_abi.so");
  EXPECT_NE(err.find("was built for alight ABI 42, this alight (" ALIGHT_VERSION ") has ABI 1: rebuild the plugin"), std::string::npos) << err;
}

TEST(PluginLoader, MissingSymbol) {
  std::string err = load_error("missing_symbol.so");
  EXPECT_NE(err.find("cannot load: missing symbol alight_function_that_does_not_exist"), std::string::npos) << err;
}

TEST(PluginLoader, DuplicateStageType) {
  ASSERT_FALSE(PluginRegistry::instance().load_named("testkit", {ALIGHT_TEST_PLUGIN_DIR}));
  std::string err = load_error("duplicate.so");
  EXPECT_NE(err.find("defines stage type 'testkit.counter', already defined by plugin 'testkit'"), std::string::npos)
      << err;
}

TEST(PluginLoader, LoadingTheSameFileTwiceIsFine) {
  EXPECT_FALSE(PluginRegistry::instance().load_named("testkit", {ALIGHT_TEST_PLUGIN_DIR}));
  EXPECT_FALSE(PluginRegistry::instance().load_named("testkit", {ALIGHT_TEST_PLUGIN_DIR}));
}

TEST(PluginLoader, NamedPluginNotFoundListsWhereItLooked) {
  auto err = PluginRegistry::instance().load_named("vision9", {"/a", "/b"});
  ASSERT_TRUE(err);
  EXPECT_EQ(*err, "plugin 'vision9' not found (looked for vision9.so in: /a, /b)");
}

// A plugin name is a file name in the plugin folders: "../x" reached a library
// outside them, and a stage type "../bad_plugins/bad_abi.t" (whose plugin is
// guessed from the part before the dot) loaded it.
TEST(PluginLoader, APluginNameIsNeverAPath) {
  auto err = PluginRegistry::instance().load_named("../bad_plugins/bad_abi", {ALIGHT_TEST_PLUGIN_DIR});
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("plugin name '../bad_plugins/bad_abi' is not a file name"), std::string::npos) << *err;
  EXPECT_TRUE(PluginRegistry::instance().load_named("", {ALIGHT_TEST_PLUGIN_DIR}));
}

TEST(PluginLoader, GraphReportsAPluginProblemAtItsLine) {
  std::vector<alight::Problem> problems;
  auto g = testutil::load(testutil::graph(R"(<plugin path=")" ALIGHT_BAD_PLUGIN_DIR R"(/bad_abi.so"/>
<plugin name="no_such_plugin"/>
<stage name="c" type="testkit.counter" rate_hz="1"/>)"),
                          problems);
  EXPECT_FALSE(g);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].line, 2);
  EXPECT_NE(problems[0].message.find("ABI 42"), std::string::npos);
  EXPECT_EQ(problems[1].line, 3);
  EXPECT_NE(problems[1].message.find("plugin 'no_such_plugin' not found"), std::string::npos);
}

}  // namespace
