// A campaign's scenarios, identity and outputs (campaign.hpp): what one
// machine's campaign and a merge of its shards write alike.

#include "campaign.hpp"

#include <alight/version.hpp>

#include <openssl/evp.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <set>

namespace control {

namespace fs = std::filesystem;

uint64_t mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

Scenario draw(uint64_t campaign_seed, int index, const Envelope& env) {
  std::mt19937_64 rng(mix(campaign_seed * 1000003 + static_cast<uint64_t>(index)));
  std::uniform_real_distribution<double> u(0, 1);
  Scenario s;
  s.index = index;
  s.seed = mix(campaign_seed ^ (0x5851f42d4c957f2dull * (index + 1))) >> 16;
  // Uniform over the hemisphere's volume between the two ranges and elevations.
  const double r3 = std::pow(env.min_range, 3) +
                    u(rng) * (std::pow(env.max_range, 3) - std::pow(env.min_range, 3));
  s.range_m = std::cbrt(r3);
  s.elevation_deg = env.min_elevation + u(rng) * (env.max_elevation - env.min_elevation);
  s.azimuth_deg = 360 * u(rng);
  s.heading_deg = 360 * u(rng);
  s.wind_kmh = env.max_wind * u(rng);
  s.wind_from_deg = 360 * u(rng);
  // Gusts above the mean grow with it, to max_gust at max_wind (none without wind).
  const double gust_share = u(rng) * (env.max_wind > 0 ? s.wind_kmh / env.max_wind : 0.0);
  s.gust_kmh = s.wind_kmh + (env.max_gust - env.max_wind) * gust_share;
  s.turbulence_kmh = 0.15 * s.wind_kmh;
  s.sun_azimuth_deg = 360 * u(rng);
  s.sun_elevation_deg = 20 + 50 * u(rng);
  return s;
}

/// A camera as ordinary ones are, drawn for run `index` from a generator of
/// its own (the scenarios' draws are those of a clean campaign): noise or none
/// (an ISP's denoiser), a video gamma or linear, JPEG at quality 50–90 or
/// none, vignetting to 50 % at the corners, defocus to σ = 1.5 px.
Scenario::Imaging draw_imaging(uint64_t campaign_seed, int index) {
  std::mt19937_64 rng(mix(campaign_seed * 1000003 + static_cast<uint64_t>(index)) ^
                      0x696d6167696e67ull);
  std::uniform_real_distribution<double> u(0, 1);
  Scenario::Imaging i;
  i.noise = u(rng) < 0.5;
  i.gamma = u(rng) < 0.5 ? 2.2 : 1.0;
  i.jpeg_quality = u(rng) < 0.5 ? static_cast<int>(50 + 40 * u(rng)) : 0;
  i.vignetting = 0.5 * u(rng);
  i.defocus_px = 1.5 * u(rng);
  return i;
}

Scenario Campaign::scenario(int index) const {
  Scenario s = draw(seed, index, env);
  if (imaging == "degraded") s.imaging = draw_imaging(seed, index);
  return s;
}

nlohmann::ordered_json Campaign::to_json() const {
  return {{"seed", seed},
          {"runs", runs},
          {"graph", graph},
          {"graph_sha256", graph_sha256},
          {"imaging", imaging},
          {"faults", fault_kinds},
          {"sets", sets},
          {"envelope",
           {{"min_range_m", env.min_range},
            {"max_range_m", env.max_range},
            {"min_elevation_deg", env.min_elevation},
            {"max_elevation_deg", env.max_elevation},
            {"max_wind_kmh", env.max_wind},
            {"max_gust_kmh", env.max_gust}}},
          {"timeout_s", timeout_s},
          {"extra", extra},
          {"build", build}};
}

std::optional<std::string> parse_shard(const std::string& text, int runs, Shard& shard) {
  int index = 0, count = 0;
  char end = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &index, &count, &end) != 2 || count < 1 || index < 1 ||
      index > count)
    return "'" + text + "' is not I/N with 1 <= I <= N";
  if (count > runs)
    return std::to_string(count) + " shards of " + std::to_string(runs) +
           " runs would leave shards without a run";
  shard = {index, count};
  return std::nullopt;
}

namespace {

/// How a run ended: landed on the pad; not landed but hovering safely at the
/// end (aborted, or held by the autopilot's failsafe); or failed (touched down
/// off the pad or too hard, crashed, stopped, still moving at the end).
std::string outcome(const nlohmann::json& report, int exit_code) {
  if (!report.is_object() || exit_code != 0) return "failed";
  const nlohmann::json& l = report.contains("landing") ? report["landing"] : nlohmann::json();
  if (l.is_object() && l.value("success", false)) return "landed";
  const nlohmann::json& w = report.contains("world") ? report["world"] : nlohmann::json();
  if (!w.is_object() || w.value("touchdowns", 1) != 0 || !w.contains("final_v_n")) return "failed";
  const auto& v = w["final_v_n"];
  const double speed = std::hypot(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  return speed < 1.0 ? "hovering" : "failed";
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - lo);
}

const nlohmann::json& landing_of(const RunRecord& r) {
  static const nlohmann::json kNone;
  return r.result.is_object() && r.result.contains("landing") ? r.result["landing"] : kNone;
}

void write_csv_header(std::ostream& csv, const Campaign& c) {
  csv << "run,seed,start_n_m,start_e_m,start_h_m,range_m,elevation_deg,azimuth_deg,wind_kmh,wind_"
         "from_deg,gust_kmh,"
         "sun_azimuth_deg,sun_elevation_deg,success,vz_cms,v_north_cms,v_east_cms,vhor_cms,td_n_cm,"
         "td_e_cm,target_n_cm,"
         "target_e_cm,error_cm,heading_deg,target_heading_deg,sim_s,exit_code"
      << (c.imaging == "degraded" ? ",noise,gamma,jpeg_quality,vignetting,defocus_px" : "")
      << (c.fault_kinds.empty() ? "" : ",fault_kind,fault,outcome") << "\n";
}

/// One row of runs.csv: the columns of the paper's figure 10 and more.
void write_csv_row(std::ostream& csv, const RunRecord& r) {
  const Scenario& s = r.scenario;
  const nlohmann::json& l = landing_of(r);
  const bool ok = l.is_object() && l.value("success", false);
  const bool touched = l.is_object() && l.contains("touchdown_error_m");
  auto get = [&](const char* k, double scale) {
    return touched && l.contains(k) ? num(l[k].get<double>() * scale) : std::string();
  };
  auto pair = [&](const char* k, int i, double scale) {
    return touched && l.contains(k) ? num(l[k][i].get<double>() * scale) : std::string();
  };
  csv << s.index << "," << s.seed << "," << num(s.n()) << "," << num(s.e()) << "," << num(s.h())
      << "," << num(s.range_m) << "," << num(s.elevation_deg) << "," << num(s.azimuth_deg) << ","
      << num(s.wind_kmh) << "," << num(s.wind_from_deg) << "," << num(s.gust_kmh) << ","
      << num(s.sun_azimuth_deg) << "," << num(s.sun_elevation_deg) << "," << (ok ? 1 : 0) << ","
      << get("vz_mps", 100) << "," << get("v_north_mps", 100) << "," << get("v_east_mps", 100)
      << "," << get("vhor_mps", 100) << "," << pair("touchdown_ne_m", 0, 100) << ","
      << pair("touchdown_ne_m", 1, 100) << ","
      << (l.is_object() && l.contains("target_ne_m") ? num(l["target_ne_m"][0].get<double>() * 100)
                                                     : "")
      << ","
      << (l.is_object() && l.contains("target_ne_m") ? num(l["target_ne_m"][1].get<double>() * 100)
                                                     : "")
      << "," << get("touchdown_error_m", 100) << "," << get("heading_deg", 1) << ","
      << get("target_heading_deg", 1) << ","
      << (r.result.is_object() ? num(r.result.value("duration_s", 0.0)) : "") << "," << r.exit_code;
  if (s.imaging)
    csv << "," << s.imaging->noise << "," << num(s.imaging->gamma) << "," << s.imaging->jpeg_quality
        << "," << num(s.imaging->vignetting) << "," << num(s.imaging->defocus_px);
  if (!r.fault_kind.empty()) {
    // What was injected, and whether it struck before the run ended (its hits, from the report).
    std::string struck;
    if (r.result.is_object() && r.result.contains("faults"))
      for (const auto& f : r.result["faults"])
        struck += " hits=" + std::to_string(f.value("hits", 0));
    csv << "," << r.fault_kind << ",\"" << r.fault_text << struck << "\","
        << outcome(r.result, r.exit_code);
  }
  csv << "\n";
}

}  // namespace

nlohmann::json report_outcome(const nlohmann::json& report) {
  if (!report.is_object()) return {};
  nlohmann::json kept = nlohmann::json::object();
  for (const char* key : {"landing", "duration_s", "faults", "world"})
    if (report.contains(key)) kept[key] = report[key];
  return kept;
}

int write_results(const std::string& dir, const Campaign& c, const std::vector<RunRecord>& runs) {
  std::ofstream csv(dir + "/runs.csv");
  write_csv_header(csv, c);
  nlohmann::ordered_json by_fault = nlohmann::ordered_json::object();
  std::vector<double> errors, vz, vhor;
  int successes = 0;
  for (const RunRecord& r : runs) {
    write_csv_row(csv, r);
    const nlohmann::json& l = landing_of(r);
    successes += l.is_object() && l.value("success", false);
    if (l.is_object() && l.contains("touchdown_error_m")) {
      errors.push_back(l["touchdown_error_m"].get<double>());
      vz.push_back(l["vz_mps"].get<double>());
      vhor.push_back(l["vhor_mps"].get<double>());
    }
    if (!r.fault_kind.empty()) {
      nlohmann::ordered_json& k = by_fault[r.fault_kind];
      if (k.is_null()) k = {{"runs", 0}, {"landed", 0}, {"hovering", 0}, {"failed", 0}};
      const std::string how = outcome(r.result, r.exit_code);
      k["runs"] = k["runs"].get<int>() + 1;
      k[how] = k[how].get<int>() + 1;
    }
  }
  auto mean = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  };
  auto maxv = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  auto minv = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
  };
  const int counted = static_cast<int>(runs.size());
  nlohmann::ordered_json summary;
  summary["runs"] = counted;
  summary["imaging"] = c.imaging;
  if (!c.fault_kinds.empty()) summary["faults"] = by_fault;
  summary["success_rate"] = counted ? static_cast<double>(successes) / counted : 0.0;
  summary["touchdown_error_m"] = {
      {"mean", mean(errors)}, {"p95", percentile(errors, 0.95)}, {"max", maxv(errors)}};
  summary["vz_mps"] = {{"min", minv(vz)}, {"max", maxv(vz)}};
  summary["vhor_mps"] = {{"mean", mean(vhor)}, {"max", maxv(vhor)}};
  summary["seed"] = c.seed;
  summary["graph"] = c.graph;
  std::ofstream(dir + "/summary.json") << summary.dump(2) << "\n";
  std::printf("%s\n", summary.dump(2).c_str());
  return counted - successes;
}

void write_timing(const std::string& dir, const std::vector<RunRecord>& runs,
                  const Timing& timing) {
  std::ofstream csv(dir + "/timing.csv");
  csv << "run,cpu_s,wall_s\n";
  double sim_total = 0, cpu_total = 0;
  for (const RunRecord& r : runs) {
    csv << r.scenario.index << "," << num(r.cpu_s) << "," << num(r.wall_s) << "\n";
    if (r.result.is_object()) sim_total += r.result.value("duration_s", 0.0), cpu_total += r.cpu_s;
  }
  nlohmann::ordered_json t;
  // The campaign processes' own CPU time counts too: they loaded the plugins that forked runs use.
  const double cpu = cpu_total + timing.campaign_cpu_s;
  t["realtime_factor"] = cpu > 0 ? sim_total / cpu : 0.0;  // simulated seconds per CPU second
  t["sim_s"] = sim_total;
  t["cpu_s"] = {{"runs", cpu_total}, {"campaign", timing.campaign_cpu_s}};
  t["wall_s"] = timing.wall_s;
  t["shards"] = timing.shards;
  std::ofstream(dir + "/timing.json") << t.dump(2) << "\n";
}

void write_manifest(const std::string& dir, const Campaign& campaign, const Shard& shard,
                    const std::vector<RunRecord>& runs, const Timing& timing) {
  nlohmann::ordered_json m;
  m["campaign"] = campaign.to_json();
  m["shard"] = {{"index", shard.index},
                {"count", shard.count},
                {"first_run", shard.first(campaign.runs)},
                {"end_run", shard.end(campaign.runs)}};
  nlohmann::ordered_json records = nlohmann::ordered_json::array();
  for (const RunRecord& r : runs)
    records.push_back({{"run", r.scenario.index},
                       {"exit_code", r.exit_code},
                       {"report", r.result.is_object()},
                       {"fault_kind", r.fault_kind},
                       {"fault", r.fault_text},
                       {"cpu_s", r.cpu_s},
                       {"wall_s", r.wall_s}});
  m["records"] = std::move(records);
  m["timing"] = timing.shards;
  // Written last and renamed into place: a shard that did not finish has none.
  const std::string tmp = dir + "/campaign.json.tmp";
  std::ofstream(tmp) << m.dump(1) << "\n";
  std::error_code ec;
  fs::rename(tmp, dir + "/campaign.json", ec);
  if (ec)
    std::fprintf(stderr, "alight campaign: cannot write '%s/campaign.json': %s\n", dir.c_str(),
                 ec.message().c_str());
}

namespace {

std::string find_plot_script() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (fs::path base = exe.parent_path(); !base.empty() && base != base.root_path();
       base = base.parent_path())
    for (auto candidate : {base / "share" / "alight" / "scripts" / "plot_campaign.py",
                           base / "scripts" / "plot_campaign.py"})
      if (fs::exists(candidate, ec)) return candidate.string();
  return {};
}

}  // namespace

void draw_plots(const std::string& dir) {
  const std::string script = find_plot_script();
  if (script.empty()) {
    std::fprintf(stderr, "alight campaign: plot_campaign.py not found; no plots\n");
    return;
  }
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir + "'";
  if (std::system(cmd.c_str()) != 0)
    std::fprintf(stderr, "alight campaign: plotting failed (%s)\n", cmd.c_str());
}

namespace {

/// The SHA-256 in hex of the bytes that `feed` hands to the update it is given.
template <class Feed>
std::string sha256_hex(Feed feed) {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  if (!ctx || EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) != 1)
    std::abort();  // no SHA-256: a broken OpenSSL
  feed([ctx](const char* data, size_t size) { EVP_DigestUpdate(ctx, data, size); });
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  EVP_DigestFinal_ex(ctx, digest, &size);
  EVP_MD_CTX_free(ctx);
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) {
    char b[3];
    std::snprintf(b, sizeof b, "%02x", digest[i]);
    hex += b;
  }
  return hex;
}

}  // namespace

std::string file_sha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return sha256_hex([&](auto update) {
    std::vector<char> buffer(1 << 16);
    while (in.read(buffer.data(), buffer.size()) || in.gcount() > 0)
      update(buffer.data(), static_cast<size_t>(in.gcount()));
  });
}

std::string build_identity() {
  // alight's files are those under the folder above the program's bin/ (the
  // build tree or the install prefix); they are named relative to it, so that
  // the same binaries installed elsewhere are the same build.
  std::error_code ec;
  const fs::path root = fs::read_symlink("/proc/self/exe", ec).parent_path().parent_path();
  std::set<std::string> mapped;
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    const size_t slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    if (path.rfind(root.string() + "/", 0) == 0) mapped.insert(path);
  }
  std::string list;
  for (const std::string& path : mapped)
    list += fs::relative(path, root, ec).string() + " " + file_sha256(path) + "\n";
  return std::string(ALIGHT_VERSION) + " " +
         sha256_hex([&](auto update) { update(list.data(), list.size()); });
}

}  // namespace control
