// Every validation problem has a bad graph file in tests/graphs/bad/ whose
// offending lines carry a comment `<!-- expect: message -->` (or, in an included
// fragment, `<!-- expect(top.xml): message -->`). Loading the file must report
// exactly those problems: each at its file and line, each containing its message.

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

namespace fs = std::filesystem;

namespace {

struct Expectation {
  std::string file;
  int line;
  std::string message;
};

std::vector<Expectation> expectations_in(const fs::path& file, const std::string& top) {
  std::vector<Expectation> out;
  std::ifstream in(file);
  std::string line;
  static const std::regex marker(R"(<!-- expect(?:\(([^)]*)\))?: (.*?) -->)");
  for (int n = 1; std::getline(in, line); ++n) {
    for (std::sregex_iterator it(line.begin(), line.end(), marker), end; it != end; ++it) {
      std::string owner = (*it)[1].str();
      if (owner.empty() ? file.filename() != top : owner != top) continue;
      out.push_back({file.string(), n, (*it)[2].str()});
    }
  }
  return out;
}

std::vector<std::string> bad_graphs() {
  std::vector<std::string> v;
  for (auto& e : fs::directory_iterator(fs::path(ALIGHT_SOURCE_DIR) / "tests/graphs/bad"))
    if (e.path().extension() == ".xml") v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

class BadGraph : public testing::TestWithParam<std::string> {};

TEST_P(BadGraph, ReportsEveryProblemAtItsLine) {
  const fs::path dir = fs::path(ALIGHT_SOURCE_DIR) / "tests/graphs/bad";
  const std::string top = GetParam();
  std::vector<Expectation> expected = expectations_in(dir / top, top);
  for (auto& e : fs::directory_iterator(dir / "fragments")) {
    auto more = expectations_in(e.path(), top);
    expected.insert(expected.end(), more.begin(), more.end());
  }
  ASSERT_FALSE(expected.empty()) << top << " has no expect markers";

  std::vector<alight::Problem> problems;
  auto graph = alight::Graph::load((dir / top).string(), testutil::load_options(), problems);
  EXPECT_FALSE(graph);
  std::string all;
  for (auto& p : problems) all += "  " + p.str() + "\n";
  for (const Expectation& e : expected) {
    bool found = false;
    for (const alight::Problem& p : problems)
      found = found || (fs::path(p.file).filename() == fs::path(e.file).filename() && p.line == e.line &&
                        p.message.find(e.message) != std::string::npos);
    EXPECT_TRUE(found) << "expected at " << fs::path(e.file).filename().string() << ":" << e.line << ": " << e.message
                       << "\nreported:\n" << all;
  }
  EXPECT_EQ(problems.size(), expected.size()) << "reported:\n" << all;
}

INSTANTIATE_TEST_SUITE_P(Files, BadGraph, testing::ValuesIn(bad_graphs()), [](const auto& info) {
  std::string n = info.param.substr(0, info.param.size() - 4);
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

TEST(GraphValidation, CommandLineSetsAreChecked) {
  std::vector<alight::Problem> problems;
  auto g = testutil::load(testutil::graph(R"(<stage name="p" type="testkit.params" rate_hz="10"/>)"), problems,
                          {"p.count=5", "p.gain=2", "q.count=1", "p.nope=1", "garbage"});
  EXPECT_FALSE(g);
  std::string all;
  for (auto& p : problems) all += p.str() + "\n";
  EXPECT_EQ(problems.size(), 4u) << all;
  EXPECT_NE(all.find("--set p.gain=2: parameter 'gain' (double, 1): 2 is out of range [0, 1]"), std::string::npos) << all;
  EXPECT_NE(all.find("--set q.count=1: no stage 'q'"), std::string::npos) << all;
  EXPECT_NE(all.find("--set p.nope=1: unknown parameter 'nope'"), std::string::npos) << all;
  EXPECT_NE(all.find("--set garbage: expected stage.param=value"), std::string::npos) << all;
}

TEST(GraphValidation, BoundParametersSetTheirMembersAndAreCheckedTogether) {
  const std::string xml = testutil::graph(R"(
    <stage name="w" type="testkit.window" rate_hz="10"><param name="lo" value="5"/></stage>)");
  std::vector<alight::Problem> problems;
  EXPECT_FALSE(testutil::load(xml, problems));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].message, "stage 'w': lo must be below hi");
  EXPECT_EQ(problems[0].line, 3) << "at the stage's element";

  problems.clear();
  auto g = testutil::load(xml, problems, {"w.hi=7.5", "w.label=abc"});
  ASSERT_TRUE(g) << (problems.empty() ? "" : problems[0].str());
  auto r = g->run({.duration_s = 0.5, .print_summary = false, .handle_signals = false});
  const auto w = nlohmann::json::parse(r.report_json)["w"];
  EXPECT_EQ(w["lo"], 5.0) << "the graph's value reached the member";
  EXPECT_EQ(w["hi"], 7.5) << "and --set's";
  EXPECT_EQ(w["label_size"], 3);

  auto defaults =
      testutil::run(testutil::graph(R"(<stage name="w" type="testkit.window" rate_hz="10"/>)"),
                    {.duration_s = 0.5});
  EXPECT_EQ(defaults["w"]["lo"], -1.0) << "the member's initial value is the default";
  EXPECT_EQ(defaults["w"]["hi"], 1.0);
}

TEST(GraphValidation, CommandLineSetOverridesTheGraphFile) {
  auto report = testutil::run(testutil::graph(R"(
    <stage name="c" type="testkit.counter" rate_hz="10"><param name="stop_after" value="100"/></stage>
    <stage name="s" type="testkit.sink" trigger="in"/>
    <connect from="c.out" to="s.in"/>)"),
                              {.duration_s = 100.0});
  EXPECT_EQ(report["s"]["received"], 100);
  std::vector<alight::Problem> problems;
  auto g = testutil::load(testutil::graph(R"(
    <stage name="c" type="testkit.counter" rate_hz="10"><param name="stop_after" value="100"/></stage>
    <stage name="s" type="testkit.sink" trigger="in"/>
    <connect from="c.out" to="s.in"/>)"),
                          problems, {"c.stop_after=7"});
  ASSERT_TRUE(g);
  auto r = g->run({.duration_s = 100.0, .print_summary = false, .handle_signals = false});
  EXPECT_EQ(nlohmann::json::parse(r.report_json)["s"]["received"], 7);
}

TEST(GraphValidation, IncludesMergeStagesAndResolveRelativeToTheIncludingFile) {
  std::string dir = testutil::temp_dir();
  fs::create_directories(dir + "/sub");
  testutil::write_file(dir + "/sub/part.xml", R"(<graph name="part">
    <stage name="c" type="testkit.counter" rate_hz="10"><param name="stop_after" value="3"/></stage>
  </graph>)");
  testutil::write_file(dir + "/top.xml", R"(<graph>
    <include file="sub/part.xml"/>
    <stage name="s" type="testkit.sink" trigger="in"/>
    <connect from="c.out" to="s.in"/>
  </graph>)");
  std::vector<alight::Problem> problems;
  auto g = alight::Graph::load(dir + "/top.xml", testutil::load_options(), problems);
  ASSERT_TRUE(g) << (problems.empty() ? "" : problems[0].str());
  auto r = g->run({.print_summary = false, .handle_signals = false});
  EXPECT_EQ(nlohmann::json::parse(r.report_json)["s"]["received"], 3);
  fs::remove_all(dir);
}

TEST(GraphValidation, AnIncludedGraphsSettingsAreDefaults) {
  std::string dir = testutil::temp_dir();
  testutil::write_file(dir + "/base.xml", R"(<graph name="base" duration_s="0.5" seed="9" clock="sim">
    <stage name="c" type="testkit.counter" rate_hz="10"/>
  </graph>)");
  testutil::write_file(dir + "/top.xml", R"(<graph seed="3"><include file="base.xml"/></graph>)");
  std::vector<alight::Problem> problems;
  auto g = alight::Graph::load(dir + "/top.xml", testutil::load_options(), problems);
  ASSERT_TRUE(g) << (problems.empty() ? "" : problems[0].str());
  auto r = nlohmann::json::parse(g->run({.print_summary = false, .handle_signals = false}).report_json);
  EXPECT_EQ(r["duration_s"], 0.5) << "from the included file";
  EXPECT_EQ(r["seed"], 3) << "the including file's own wins";
  fs::remove_all(dir);
}

TEST(GraphValidation, UnreadableGraphFileIsAProblemNotACrash) {
  std::vector<alight::Problem> problems;
  auto g = alight::Graph::load("/nonexistent/graph.xml", testutil::load_options(), problems);
  EXPECT_FALSE(g);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].str(), "/nonexistent/graph.xml: cannot read graph file: No such file or directory");
}

}  // namespace
