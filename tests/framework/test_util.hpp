#pragma once
// Helpers shared by the framework tests.

#include <alight/runtime.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace testutil {

/// False under ThreadSanitizer (the preset tsan), which runs everything 5 to 15
/// times slower: a test then still runs its threads, which is what TSan checks,
/// and its results, but not the rates, latencies and deadlines that only a
/// build at full speed keeps.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
inline constexpr bool kFullSpeed = false;
#else
inline constexpr bool kFullSpeed = true;
#endif

/// Load options that find the testkit and the built plugins, and nothing else.
alight::LoadOptions load_options(std::vector<std::string> sets = {});

/// Loads a graph from XML text (named `name` in messages; relative paths are
/// anchored in a fresh temporary folder).
std::unique_ptr<alight::Graph> load(const std::string& xml, std::vector<alight::Problem>& problems,
                                    std::vector<std::string> sets = {}, const std::string& name = "test.xml");

/// Loads (asserting it is valid) and runs quietly; returns the parsed report.
nlohmann::json run(const std::string& xml, alight::RunOptions options, alight::RunResult* result = nullptr);

/// A new empty folder under the system temporary folder.
std::string temp_dir();
std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);
std::vector<nlohmann::json> read_jsonl(const std::string& path);

/// The stage object of `report` named `name`.
const nlohmann::json& stage_report(const nlohmann::json& report, const std::string& name);

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};
/// Runs a shell command, capturing stdout and stderr.
CommandResult run_command(const std::string& command);

/// Runs each command of `cases`, which must exit `code` with its message on
/// stderr; returns what went otherwise, a line each (empty: all as expected).
std::string unexpected_refusals(const std::vector<std::pair<std::string, std::string>>& cases, int code = 2);

/// Everything from "<graph" to "</graph>" with the testkit plugin folder named.
std::string graph(const std::string& body, const std::string& attributes = "");

}  // namespace testutil
