// `alight envelope`: the vision system's accuracy over the 20 m hemisphere, the
// paper's figure 6, by the paper's method (feature noise model) and end-to-end
// (rendered frames through the whole detector). Writes envelope.csv,
// envelope_summary.json and plots (scripts/plot_envelope.py) into --out.

#include <envelope/envelope.hpp>

#include <alight/cli_checks.hpp>
#include <alight/plugin.hpp>
#include <landing/angles.hpp>
#include <landing/data_paths.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace landing::envelope {
namespace {

namespace fs = std::filesystem;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos), j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - i) * (v[j] - v[i]);
}

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

/// One line of progress on stderr, rewritten in place.
class Progress {
 public:
  Progress(const char* what, size_t total) : what_(what), total_(total) {}
  void step(size_t done) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::fprintf(stderr, "\ralight envelope: %-8s %5zu/%zu positions, %5.1f s", what_, done,
                 total_, s);
    if (done == total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  const char* what_;
  size_t total_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

/// The accuracy targets' statistics (issue 4, item 9) over the positions of
/// 1–20 m and elevations 25–90°.
nlohmann::json targets(const std::vector<PositionResult>& results) {
  std::vector<double> pos, att;
  int frames_in_view = 0, detected_in_view = 0, wrong = 0;
  nlohmann::json per_range = nlohmann::json::object();
  std::map<double, std::vector<const PositionResult*>> by_range;
  for (const auto& r : results) {
    if (r.point.range_m < 1 || r.point.range_m > 20 || r.point.elevation_deg < 25) continue;
    pos.insert(pos.end(), r.position_errors.begin(), r.position_errors.end());
    att.insert(att.end(), r.attitude_errors.begin(), r.attitude_errors.end());
    if (r.triplet_in_view) frames_in_view += r.n, detected_in_view += r.detected;
    wrong += r.wrong;
    by_range[r.point.range_m].push_back(&r);
  }
  auto stats = [](const std::vector<double>& p, const std::vector<double>& a, int in_view,
                  int detected, int wrong) {
    return nlohmann::json{{"detections", p.size()},
                          {"frames_with_triplet_in_view", in_view},
                          {"detection_rate", in_view ? double(detected) / in_view : NAN},
                          {"wrong", wrong},
                          {"median_position_pct", 100 * quantile(p, 0.5)},
                          {"p95_position_pct", 100 * quantile(p, 0.95)},
                          {"median_attitude_deg", quantile(a, 0.5) / kDeg},
                          {"p95_attitude_deg", quantile(a, 0.95) / kDeg}};
  };
  nlohmann::json out = stats(pos, att, frames_in_view, detected_in_view, wrong);
  for (const auto& [range, rs] : by_range) {
    std::vector<double> p, a;
    int in_view = 0, detected = 0, w = 0;
    for (const auto* r : rs) {
      p.insert(p.end(), r->position_errors.begin(), r->position_errors.end());
      a.insert(a.end(), r->attitude_errors.begin(), r->attitude_errors.end());
      if (r->triplet_in_view) in_view += r->n, detected += r->detected;
      w += r->wrong;
    }
    per_range[number(range)] = stats(p, a, in_view, detected, w);
    // Where in the range's ring the tail comes from.
    std::map<double, std::vector<double>> by_elevation;
    for (const auto* r : rs)
      by_elevation[r->point.elevation_deg].insert(by_elevation[r->point.elevation_deg].end(),
                                                  r->position_errors.begin(),
                                                  r->position_errors.end());
    for (const auto& [el, e] : by_elevation)
      per_range[number(range)]["p95_position_pct_by_elevation_deg"][number(el)] =
          100 * quantile(e, 0.95);
  }
  out["per_range_m"] = per_range;
  return out;
}

int run(int argc, char** argv) {
  CLI::App app{
      "The vision system's accuracy over the 20 m hemisphere (the paper's figure 6): horizontal, "
      "vertical and attitude RMS errors of the camera pose over range × elevation × azimuth, by "
      "the paper's method (feature noise model, many samples per position) and end-to-end "
      "(frames rendered by the simulated camera through the whole detector).",
      "alight envelope"};
  std::string out = "docs/figures", camera_file = CameraModel::default_path(),
              pad_file = Pad::default_path();
  bool quick = false, no_plots = false;
  int samples = 1000, frames = 10;
  uint64_t seed = 1;
  PaperMethodOptions paper;
  app.add_option("--out", out, "Output folder (default docs/figures)");
  app.add_flag("--quick", quick,
               "A coarse grid (2, 5, 10, 20 m × 30, 60, 90° × 3 azimuths), 50 samples and 3 frames "
               "per position, unless given");
  auto* samples_opt = app.add_option("--samples", samples, "Paper method: samples per position (default 1000)")
                          ->check(alight::within(alight::Bounds::closed(1, 1e6)));
  auto* frames_opt = app.add_option("--frames", frames, "End-to-end: rendered frames per position (default 10)")
                         ->check(alight::within(alight::Bounds::closed(1, 1e4)));
  app.add_option("--seed", seed, "Seed of the feature noise and of the frames' sensor noise");
  app.add_option("--camera", camera_file, "Camera calibration (default cameras/default_384x288.yaml)");
  app.add_option("--pad", pad_file, "Pad file (default: the project's default pad)");
  app.add_option("--edge-rms-px", paper.edge_rms_px,
                 "Paper method: fit residual of the edge points [px] (default 0.05)")
      ->check(alight::within(alight::Bounds::above(0, 100)));
  app.add_flag("--no-plots", no_plots, "Only the CSV and the summary");
  app.footer("Exit codes: 0 done, 1 bad input, cannot write or cannot plot, 2 usage.");
  if (auto code = alight::parse_arguments(app, argc, argv)) return *code;
  if (quick && !samples_opt->count()) samples = 50;
  if (quick && !frames_opt->count()) frames = 3;
  paper.samples = samples;

  std::string error;
  const auto camera = CameraModel::load(camera_file, error);
  if (!camera) return std::fprintf(stderr, "alight envelope: %s\n", error.c_str()), 1;
  const auto pad = Pad::load(pad_file, error);
  if (!pad) return std::fprintf(stderr, "alight envelope: %s\n", error.c_str()), 1;
  std::error_code ec;
  fs::create_directories(out, ec);
  const std::string csv_path = (fs::path(out) / "envelope.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) return std::fprintf(stderr, "alight envelope: %s: cannot write\n", csv_path.c_str()), 1;

  const Grid grid = quick ? Grid::quick() : Grid::full();
  const std::vector<GridPoint> points = grid.points();

  std::vector<PositionResult> by_paper, rendered;
  {
    std::mt19937_64 rng(seed);
    Progress progress("paper", points.size());
    for (const GridPoint& p : points) {
      by_paper.push_back(paper_method(*camera, *pad, p, paper, rng));
      progress.step(by_paper.size());
    }
  }
  int no_pad_frames = 0, false_detections = 0;
  {
    RenderedEvaluator evaluator(*camera, *pad);
    // Frames of the ground alone, on each kind of ground.
    std::vector<std::unique_ptr<RenderedEvaluator>> grounds;
    for (auto g : {sim_camera::Ground::kGrass, sim_camera::Ground::kSnow, sim_camera::Ground::kConcrete}) {
      sim_camera::Scene scene;
      scene.ground = g;
      grounds.push_back(std::make_unique<RenderedEvaluator>(*camera, *pad, scene));
    }
    Progress progress("rendered", points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      const uint64_t frame_seed = seed * 1000003ull + i * frames;
      rendered.push_back(evaluator.evaluate(points[i], frames, frame_seed));
      ++no_pad_frames;
      false_detections += grounds[i % grounds.size()]->detects_without_pad(points[i], frame_seed);
      progress.step(rendered.size());
    }
  }

  csv << "method,range_m,elevation_deg,azimuth_deg,n,detected,horiz_rms_m,vert_rms_m,att_rms_deg\n";
  for (const auto* set : {&by_paper, &rendered})
    for (const PositionResult& r : *set) {
      char line[256];
      std::snprintf(line, sizeof line, "%s,%g,%g,%g,%d,%d,%.6g,%.6g,%.6g\n",
                    set == &by_paper ? "paper" : "rendered", r.point.range_m,
                    r.point.elevation_deg, r.point.azimuth_deg, r.n, r.detected,
                    r.horizontal_rms_m, r.vertical_rms_m, r.attitude_rms_deg);
      csv << line;
    }
  csv.close();
  if (!csv) return std::fprintf(stderr, "alight envelope: %s: cannot write\n", csv_path.c_str()), 1;

  // File names only: the summary is committed with the figures.
  nlohmann::json summary{{"camera", fs::path(camera_file).filename().string()},
                         {"pad", fs::path(pad_file).filename().string()},
                         {"seed", seed},
                         {"samples_per_position", samples},
                         {"frames_per_position", frames},
                         {"edge_rms_px", paper.edge_rms_px},
                         {"positions", points.size()},
                         {"paper", targets(by_paper)},
                         {"rendered", targets(rendered)},
                         {"no_pad_frames", no_pad_frames},
                         {"false_detections", false_detections}};
  const std::string summary_path = (fs::path(out) / "envelope_summary.json").string();
  std::ofstream(summary_path) << summary.dump(2) << "\n";
  std::printf("%s\n", summary.dump(2).c_str());

  if (!no_plots) {
    const std::string script = data_file("scripts", "plot_envelope.py");
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + csv_path + "' '" + out + "'";
    if (std::system(cmd.c_str()) != 0)
      return std::fprintf(stderr, "alight envelope: plotting failed (%s)\n", cmd.c_str()), 1;
  }
  return 0;
}

}  // namespace
}  // namespace landing::envelope

int envelope_main(int argc, char** argv) {
  try {
    return landing::envelope::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "alight envelope: %s\n", e.what());
    return 1;
  }
}

// No stages: the plugin carries the command only.
ALIGHT_PLUGIN("envelope", "1.0")
ALIGHT_PLUGIN_COMMANDS(ALIGHT_COMMAND("envelope",
                                      "vision accuracy over the 20 m hemisphere (paper figure 6)",
                                      &envelope_main))
