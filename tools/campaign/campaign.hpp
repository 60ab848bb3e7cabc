#pragma once
// What `alight campaign` and `alight campaign merge` share: a run's scenario,
// drawn from (campaign seed, run index) alone; the campaign's identity, which
// every shard's output records in campaign.json; and the writing of runs.csv,
// summary.json and timing.json from the runs' records.

#include <landing/angles.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace control {

/// One landing's conditions, drawn from the run's seed.
struct Scenario {
  int index = 0;
  uint64_t seed = 0;
  double range_m = 0, elevation_deg = 0, azimuth_deg = 0, heading_deg = 0;
  double wind_kmh = 0, wind_from_deg = 0, gust_kmh = 0, turbulence_kmh = 0;
  double sun_azimuth_deg = 0, sun_elevation_deg = 0;
  /// The camera's imaging (--imaging degraded): ordinary cameras' faults.
  struct Imaging {
    bool noise = true;
    double gamma = 1, vignetting = 0, defocus_px = 0;
    int jpeg_quality = 0;
  };
  std::optional<Imaging> imaging;
  double n() const {
    return range_m * std::cos(elevation_deg * landing::kDeg) *
           std::cos(azimuth_deg * landing::kDeg);
  }
  double e() const {
    return range_m * std::cos(elevation_deg * landing::kDeg) *
           std::sin(azimuth_deg * landing::kDeg);
  }
  double h() const { return std::max(2.0, range_m * std::sin(elevation_deg * landing::kDeg)); }
};

/// The ranges scenarios are drawn from [m, deg, km/h].
struct Envelope {
  double min_range = 5, max_range = 20;
  double min_elevation = 25, max_elevation = 80;
  double max_wind = 30, max_gust = 45;
};

/// SplitMix64's finaliser: spreads a seed's bits over all 64.
uint64_t mix(uint64_t x);
/// A number as runs.csv and the runs' --set overrides write it (%.6g).
std::string num(double x);

/// Run `index`'s scenario: a function of its arguments alone, so that any
/// machine draws the same for the same run.
Scenario draw(uint64_t campaign_seed, int index, const Envelope& env);
/// Run `index`'s camera (--imaging degraded), from a generator of its own.
Scenario::Imaging draw_imaging(uint64_t campaign_seed, int index);

/// What the campaign is: everything its runs' results depend on. Two outputs
/// with equal identities hold runs of one campaign; --jobs, --timeout-s'
/// wall clock and where the output goes are not part of it.
struct Campaign {
  uint64_t seed = 1;
  int runs = 100;
  std::string graph;         // as given on the command line (summary.json names it)
  std::string graph_sha256;  // of the graph file's bytes
  std::string imaging = "clean";
  std::vector<std::string> fault_kinds, sets;
  Envelope env;
  double timeout_s = 600;
  bool extra = true;
  std::string build;  // alight's version and the SHA-256 of its binaries in this process
  nlohmann::ordered_json to_json() const;
  /// Run `index`'s scenario, as the campaign draws it.
  Scenario scenario(int index) const;
};

/// Shard `index` of `count` (1-based): a block of consecutive run indices,
/// [first, end), the blocks' sizes differing by one at most.
struct Shard {
  int index = 1, count = 1;
  int first(int runs) const {
    return static_cast<int>(static_cast<int64_t>(runs) * (index - 1) / count);
  }
  int end(int runs) const { return static_cast<int>(static_cast<int64_t>(runs) * index / count); }
  /// Whether the shard flies the extra flights of the figures (the first does).
  bool flies_extra() const { return index == 1; }
};
/// "I/N" with 1 ≤ I ≤ N ≤ runs; else what is wrong, for --shard's message.
std::optional<std::string> parse_shard(const std::string& text, int runs, Shard& shard);

/// One run's outcome, as runs.csv and summary.json need it.
struct RunRecord {
  Scenario scenario;
  std::string fault_kind, fault_text;  // empty without --faults
  int exit_code = -1;
  double cpu_s = 0, wall_s = 0;  // not a function of the run: timing.csv only
  nlohmann::json result;         // the run's report (null if it wrote none)
};

/// What runs.csv and summary.json read of a run's report (the landing, the
/// simulated duration, the faults' hits, the world's end): kept for every run
/// of a campaign, while the whole report (stages, histograms) is not.
nlohmann::json report_outcome(const nlohmann::json& report);

/// Writes DIR/runs.csv and DIR/summary.json from `runs` (in run order): both
/// functions of the campaign and its runs' reports alone, byte for byte.
/// Returns how many runs did not land.
int write_results(const std::string& dir, const Campaign& campaign,
                  const std::vector<RunRecord>& runs);

/// What a campaign (or a merge of shards) cost, for timing.json: not a
/// function of the runs.
struct Timing {
  double wall_s = 0, campaign_cpu_s = 0;
  nlohmann::ordered_json shards = nlohmann::ordered_json::array();
};
/// Writes DIR/timing.csv (each run's CPU and wall time) and DIR/timing.json
/// (the totals, the real-time factor, the hosts).
void write_timing(const std::string& dir, const std::vector<RunRecord>& runs, const Timing& timing);

/// DIR/campaign.json: the campaign's identity, the shard and each run's
/// record without its report; what `campaign merge` reads.
void write_manifest(const std::string& dir, const Campaign& campaign, const Shard& shard,
                    const std::vector<RunRecord>& runs, const Timing& timing);

/// `alight campaign merge DIR... --out DIR`.
int merge_main(int argc, char** argv);

/// Draws the plots of DIR with scripts/plot_campaign.py (said on stderr if it cannot).
void draw_plots(const std::string& dir);

/// The SHA-256 of a file's bytes in hex; empty if it cannot be read.
std::string file_sha256(const std::string& path);
/// alight's version and the SHA-256 of the alight files this process has
/// mapped (its program, its library, the plugins loaded so far).
std::string build_identity();

}  // namespace control
