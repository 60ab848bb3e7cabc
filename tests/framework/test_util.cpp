#include "test_util.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace testutil {

alight::LoadOptions load_options(std::vector<std::string> sets) {
  alight::LoadOptions o;
  o.plugin_dirs = {ALIGHT_TEST_PLUGIN_DIR, ALIGHT_PLUGIN_DIR};
  o.default_plugin_dirs = false;
  o.sets = std::move(sets);
  return o;
}

std::string temp_dir() {
  std::string tmpl = (fs::temp_directory_path() / "alight-test-XXXXXX").string();
  char* made = mkdtemp(tmpl.data());
  if (!made) throw std::runtime_error("mkdtemp failed");
  return made;
}

std::unique_ptr<alight::Graph> load(const std::string& xml, std::vector<alight::Problem>& problems,
                                    std::vector<std::string> sets, const std::string& name) {
  static const std::string dir = temp_dir();
  return alight::Graph::load_string(xml, (fs::path(dir) / name).string(), load_options(std::move(sets)), problems);
}

nlohmann::json run(const std::string& xml, alight::RunOptions options, alight::RunResult* result) {
  std::vector<alight::Problem> problems;
  auto g = load(xml, problems);
  std::string all;
  for (auto& p : problems) all += p.str() + "\n";
  EXPECT_TRUE(g) << all;
  if (!g) return {};
  options.print_summary = false;
  options.handle_signals = false;
  alight::RunResult r = g->run(options);
  if (result) *result = r;
  return nlohmann::json::parse(r.report_json);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::vector<nlohmann::json> read_jsonl(const std::string& path) {
  std::vector<nlohmann::json> v;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) v.push_back(nlohmann::json::parse(line));
  return v;
}

const nlohmann::json& stage_report(const nlohmann::json& report, const std::string& name) {
  for (const auto& s : report.at("stages"))
    if (s.at("name") == name) return s;
  throw std::runtime_error("no stage " + name + " in report");
}

CommandResult run_command(const std::string& command) {
  std::string dir = temp_dir();
  std::string out = dir + "/out", err = dir + "/err";
  int status = std::system((command + " >" + out + " 2>" + err).c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_file(out);
  r.err = read_file(err);
  fs::remove_all(dir);
  return r;
}

std::string unexpected_refusals(const std::vector<std::pair<std::string, std::string>>& cases, int code) {
  std::string out;
  for (const auto& [command, message] : cases) {
    const CommandResult r = run_command(command);
    if (r.exit_code != code || r.err.find(message) == std::string::npos)
      out += command + ": exit " + std::to_string(r.exit_code) + ", expected " + std::to_string(code) + " and '" +
             message + "'; stderr: " + r.err + "\n";
  }
  return out;
}

std::string graph(const std::string& body, const std::string& attributes) {
  return "<graph " + attributes + ">\n" + body + "\n</graph>\n";
}

}  // namespace testutil
