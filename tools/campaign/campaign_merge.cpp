// `alight campaign merge DIR... --out DIR`: joins the outputs of a campaign's
// shards (`alight campaign --shard I/N`) into the runs.csv, summary.json and
// plots that one machine's campaign of the same seed writes.

#include "campaign.hpp"

#include <alight/cli_checks.hpp>
#include <alight/runtime.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

namespace control {
namespace {

namespace fs = std::filesystem;

/// A merge's refusal: the folder or file it concerns, and what is wrong.
struct Refusal {
  std::string where, what;
};

/// One shard's output as campaign.json describes it.
struct ShardOutput {
  std::string dir;
  nlohmann::ordered_json manifest;
  Shard shard;
};

std::optional<Refusal> read_shard(const std::string& dir, ShardOutput& out) {
  const std::string path = (fs::path(dir) / "campaign.json").string();
  std::ifstream in(path);
  if (!in)
    return Refusal{dir,
                   "no campaign.json: not a campaign's output, or its campaign did not finish"};
  out.dir = dir;
  out.manifest = nlohmann::ordered_json::parse(in, nullptr, false);
  try {
    const auto& s = out.manifest.at("shard");
    out.shard = {s.at("index").get<int>(), s.at("count").get<int>()};
    const int runs = out.manifest.at("campaign").at("runs").get<int>();
    if (out.shard.count < 1 || out.shard.index < 1 || out.shard.index > out.shard.count ||
        out.shard.count > runs)
      return Refusal{path, "shard " + std::to_string(out.shard.index) + "/" +
                               std::to_string(out.shard.count) + " of a campaign of " +
                               std::to_string(runs) + " runs"};
    // Its records are its block of runs, in order: nothing more, nothing less.
    const auto& records = out.manifest.at("records");
    const int first = out.shard.first(runs), end = out.shard.end(runs);
    bool in_order = records.size() == static_cast<size_t>(end - first);
    for (size_t i = 0; in_order && i < records.size(); ++i)
      in_order = records[i].at("run").get<int>() == first + static_cast<int>(i);
    if (!in_order)
      return Refusal{path, "its records are not runs " + std::to_string(first) + " to " +
                               std::to_string(end - 1) + " of shard " +
                               std::to_string(out.shard.index) + "/" +
                               std::to_string(out.shard.count)};
  } catch (const nlohmann::json::exception& e) {
    return Refusal{
        path, out.manifest.is_discarded() ? "not JSON" : std::string("malformed: ") + e.what()};
  }
  return std::nullopt;
}

/// What differs between two campaigns' identities, as "KEY: A here, B in OTHER".
std::string difference(const nlohmann::ordered_json& here, const nlohmann::ordered_json& there,
                       const std::string& other) {
  for (const auto& [key, value] : there.items())
    if (!here.contains(key) || here[key] != value)
      return key + " " + (here.contains(key) ? here[key].dump() : "missing") + " here, " +
             value.dump() + " in " + other;
  return "more in its identity than in " + other;
}

/// The shards are one campaign's, each once, none missing.
std::optional<Refusal> check_shards(const std::vector<ShardOutput>& shards) {
  const ShardOutput& first = shards.front();
  const auto& identity = first.manifest["campaign"];
  std::vector<const ShardOutput*> by_index(first.shard.count, nullptr);
  for (const ShardOutput& s : shards) {
    if (s.manifest["campaign"] != identity)
      return Refusal{s.dir, "a shard of another campaign: " +
                                difference(s.manifest["campaign"], identity, first.dir)};
    if (s.shard.count != first.shard.count)
      return Refusal{s.dir, "one of " + std::to_string(s.shard.count) + " shards, " + first.dir +
                                " one of " + std::to_string(first.shard.count)};
    const ShardOutput*& seen = by_index[s.shard.index - 1];
    if (seen)
      return Refusal{s.dir, "shard " + std::to_string(s.shard.index) + "/" +
                                std::to_string(s.shard.count) + " again (also " + seen->dir + ")"};
    seen = &s;
  }
  std::string missing;
  for (size_t i = 0; i < by_index.size(); ++i)
    if (!by_index[i])
      missing += (missing.empty() ? "" : ", ") + std::to_string(i + 1) + "/" +
                 std::to_string(by_index.size());
  if (!missing.empty()) return Refusal{"campaign of " + first.dir, "shard " + missing + " missing"};
  return std::nullopt;
}

Campaign campaign_of(const nlohmann::ordered_json& j) {
  Campaign c;
  c.seed = j.at("seed").get<uint64_t>();
  c.runs = j.at("runs").get<int>();
  c.graph = j.at("graph").get<std::string>();
  c.graph_sha256 = j.at("graph_sha256").get<std::string>();
  c.imaging = j.at("imaging").get<std::string>();
  c.fault_kinds = j.at("faults").get<std::vector<std::string>>();
  c.sets = j.at("sets").get<std::vector<std::string>>();
  const auto& e = j.at("envelope");
  c.env = {e.at("min_range_m").get<double>(),       e.at("max_range_m").get<double>(),
           e.at("min_elevation_deg").get<double>(), e.at("max_elevation_deg").get<double>(),
           e.at("max_wind_kmh").get<double>(),      e.at("max_gust_kmh").get<double>()};
  c.timeout_s = j.at("timeout_s").get<double>();
  c.extra = j.at("extra").get<bool>();
  c.build = j.at("build").get<std::string>();
  return c;
}

/// The shard's runs, their scenarios drawn again from the campaign's identity
/// and their reports read from the shard's runs/.
std::optional<Refusal> read_records(const ShardOutput& s, const Campaign& c,
                                    std::vector<RunRecord>& records) {
  for (const auto& r : s.manifest["records"]) {
    RunRecord record;
    record.scenario = c.scenario(r.at("run").get<int>());
    record.fault_kind = r.at("fault_kind").get<std::string>();
    record.fault_text = r.at("fault").get<std::string>();
    record.exit_code = r.at("exit_code").get<int>();
    record.cpu_s = r.at("cpu_s").get<double>();
    record.wall_s = r.at("wall_s").get<double>();
    if (r.at("report").get<bool>()) {
      char name[32];
      std::snprintf(name, sizeof name, "run_%04d.json", record.scenario.index);
      const std::string path = (fs::path(s.dir) / "runs" / name).string();
      if (!fs::exists(path)) return Refusal{path, "missing, but the run wrote it"};
      std::ifstream in(path);
      record.result = report_outcome(nlohmann::json::parse(in, nullptr, false));
      if (!record.result.is_object()) return Refusal{path, "not a report"};
    }
    records.push_back(std::move(record));
  }
  return std::nullopt;
}

/// Copies what the runs and the figures' flights left in a shard's folder
/// (reports, logs, command lines, run 0's and the extra flight's histories).
std::optional<Refusal> copy_run_files(const std::string& from, const std::string& to) {
  std::error_code ec;
  const auto overwrite = fs::copy_options::overwrite_existing;
  for (const char* flight : {"history.csv", "blackout.csv"})
    if (!ec && fs::exists(fs::path(from) / flight, ec))
      fs::copy_file(fs::path(from) / flight, fs::path(to) / flight, overwrite, ec);
  if (!ec && fs::is_directory(fs::path(from) / "runs", ec))
    fs::copy(fs::path(from) / "runs", fs::path(to) / "runs",
             overwrite | fs::copy_options::recursive, ec);
  if (ec) return Refusal{from, "cannot copy its runs to " + to + ": " + ec.message()};
  return std::nullopt;
}

std::optional<Refusal> merge(const std::vector<std::string>& dirs, const std::string& out,
                             int& failures) {
  std::vector<ShardOutput> shards(dirs.size());
  for (size_t i = 0; i < dirs.size(); ++i)
    if (auto refusal = read_shard(dirs[i], shards[i])) return refusal;
  if (auto refusal = check_shards(shards)) return refusal;
  std::sort(shards.begin(), shards.end(),
            [](const auto& a, const auto& b) { return a.shard.index < b.shard.index; });
  std::error_code ec;
  fs::create_directories(fs::path(out) / "runs", ec);
  if (ec) return Refusal{out, "cannot create it: " + ec.message()};
  Campaign c;
  std::vector<RunRecord> records;
  Timing timing;
  for (const ShardOutput& s : shards) {
    if (fs::equivalent(s.dir, out, ec)) return Refusal{out, "--out is one of the shards"};
    try {
      c = campaign_of(s.manifest["campaign"]);
      if (auto refusal = read_records(s, c, records)) return refusal;
      for (const auto& t : s.manifest.at("timing")) {
        timing.shards.push_back(t);
        timing.campaign_cpu_s += t.at("cpu_s").get<double>();
        timing.wall_s =
            std::max(timing.wall_s, t.at("wall_s").get<double>());  // were they flown at once
      }
    } catch (const nlohmann::json::exception& e) {
      return Refusal{(fs::path(s.dir) / "campaign.json").string(),
                     std::string("malformed: ") + e.what()};
    }
    if (auto refusal = copy_run_files(s.dir, out)) return refusal;
  }
  const std::string abs_out = fs::absolute(out).string();
  failures = write_results(abs_out, c, records);
  write_timing(abs_out, records, timing);
  write_manifest(abs_out, c, Shard{}, records, timing);
  return std::nullopt;
}

}  // namespace

int merge_main(int argc, char** argv) {
  CLI::App app{
      "Joins the outputs of `alight campaign --shard I/N`, I = 1..N, into the runs.csv, "
      "summary.json and\n"
      "plots of the whole campaign, as one machine writes them for the same seed."};
  app.name("alight campaign merge");
  std::vector<std::string> dirs;
  std::string out;
  bool plots = true;
  app.add_option("dirs", dirs, "The shards' output folders, in any order")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "Output folder of the merged campaign")->required();
  app.add_flag("!--no-plots", plots, "Do not draw the plots");
  if (auto code = alight::parse_arguments(app, argc, argv)) return *code;
  int failures = 0;
  if (auto refusal = merge(dirs, out, failures)) {
    std::fprintf(stderr, "alight campaign merge: %s: %s\n", refusal->where.c_str(),
                 refusal->what.c_str());
    return alight::kExitInvalid;
  }
  if (plots) draw_plots(fs::absolute(out).string());
  return failures == 0 ? alight::kExitOk : alight::kExitStageFailed;
}

}  // namespace control
