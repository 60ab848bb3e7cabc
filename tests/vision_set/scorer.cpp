#include "scorer.hpp"

#include "pose_grid.hpp"

#include <landing/camera_model.hpp>
#include <landing/pad.hpp>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <set>

namespace vision_set {
namespace {

constexpr double kScopeRadiusPx = 4;     // a whole triplet of discs at least this large
constexpr double kGrossPosition = 0.10;  // of range
constexpr double kGrossAttitudeDeg = 10;

Eigen::Vector3d vector3(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}


}  // namespace

std::optional<std::vector<Entry>> read_manifest(const std::string& folder, std::string& error) {
  const std::string path = folder + "/manifest.json";
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot read it";
    return std::nullopt;
  }
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(in);
    std::vector<Entry> entries;
    for (const auto& j : manifest.at("images")) {
      Entry e;
      e.file = j.at("file");
      e.camera = j.at("camera");
      e.positive = j.at("positive");
      e.classes = j.value("classes", std::vector<std::string>{});
      if (e.positive) {
        e.truth.rvec = vector3(j.at("rvec"));
        e.truth.t = vector3(j.at("tvec"));
        e.range_m = e.truth.camera_position().norm();
        for (const auto& t : j.at("triplets")) {
          const auto& radius = t.at("min_radius_px");  // null: a disc behind the camera
          e.in_scope = e.in_scope || (t.at("in_view").get<bool>() && radius.is_number() &&
                                      radius.get<double>() >= kScopeRadiusPx);
        }
      }
      entries.push_back(std::move(e));
    }
    return entries;
  } catch (const std::exception& ex) {
    error = path + ": " + ex.what();
    return std::nullopt;
  }
}

std::vector<Outcome> score(const std::string& folder, const std::vector<Entry>& entries,
                           const landing::vision::DetectorOptions& options, std::string& error) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  std::string pad_error;
  const auto pad = landing::Pad::load(landing::Pad::default_path(), pad_error);
  if (!pad) {
    error = pad_error;
    return {};
  }
  std::map<std::string, std::unique_ptr<landing::vision::PadDetector>> detectors;
  landing::vision::DetectionTrace trace;
  std::vector<Outcome> outcomes;
  for (const Entry& e : entries) {
    auto& detector = detectors[e.camera];
    if (!detector) {
      auto camera = landing::CameraModel::load(folder + "/" + e.camera, error);
      if (!camera) return {};
      detector = std::make_unique<landing::vision::PadDetector>(*camera, *pad, options);
      detector->set_trace(&trace);
    }
    const cv::Mat img = cv::imread(folder + "/" + e.file, cv::IMREAD_GRAYSCALE);
    if (img.empty()) {
      error = folder + "/" + e.file + ": cannot read the image";
      return {};
    }
    detector->reset();
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = detector->detect({img.data, img.cols, img.rows, static_cast<ptrdiff_t>(img.step)});
    Outcome o;
    o.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    o.entry = e;
    o.found = r.found;
    o.triplet = r.triplet;
    o.reason = trace.reason;
    if (r.found && e.positive) {
      const Eigen::Vector3d c = r.pose.pose.camera_position(), c0 = e.truth.camera_position();
      o.position_error = (c - c0).norm() / e.range_m;
      const Eigen::AngleAxisd d(r.pose.pose.R() * e.truth.R().transpose());
      o.attitude_error = std::abs(d.angle()) * 180 / std::numbers::pi;
      o.gross = o.position_error > kGrossPosition || o.attitude_error > kGrossAttitudeDeg;
    }
    outcomes.push_back(std::move(o));
  }
  return outcomes;
}

Summary summarise(const std::vector<Outcome>& outcomes, const std::string& label) {
  Summary s;
  std::vector<double> position, attitude;
  for (const Outcome& o : outcomes) {
    const auto& c = o.entry.classes;
    if (!label.empty() && std::find(c.begin(), c.end(), label) == c.end()) continue;
    ++s.images;
    if (!o.entry.positive) {
      ++s.negatives;
      s.false_detections += o.found;
      continue;
    }
    s.in_scope += o.entry.in_scope;
    s.detected += o.found;
    s.detected_in_scope += o.found && o.entry.in_scope;
    s.gross += o.gross;
    if (o.found) {
      position.push_back(100 * o.position_error);
      attitude.push_back(o.attitude_error);
    }
  }
  s.median_position = synth::quantile(position, 0.5);
  s.p95_position = synth::quantile(position, 0.95);
  s.median_attitude = synth::quantile(attitude, 0.5);
  return s;
}

std::vector<std::string> labels(const std::vector<Outcome>& outcomes) {
  std::set<std::string> all;
  for (const Outcome& o : outcomes) all.insert(o.entry.classes.begin(), o.entry.classes.end());
  return {all.begin(), all.end()};
}

std::string table(const std::vector<Outcome>& outcomes) {
  std::string out =
      "| class | images | in scope | detected (in scope) | false detections | gross errors | "
      "median position error [% of range] | p95 | median attitude error [°] |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  auto row = [&](const std::string& name, const Summary& s) {
    char line[400];
    std::snprintf(line, sizeof line, "| %s | %d | %d | %d (%.1f %%) | %s | %d | %s | %s | %s |\n",
                  name.c_str(), s.images, s.in_scope, s.detected_in_scope,
                  100 * s.detection_rate(),
                  s.negatives ? (std::to_string(s.false_detections) + " of " +
                                 std::to_string(s.negatives))
                                    .c_str()
                              : "–",
                  s.gross, s.detected ? (std::to_string(s.median_position).substr(0, 5)).c_str() : "–",
                  s.detected ? (std::to_string(s.p95_position).substr(0, 5)).c_str() : "–",
                  s.detected ? (std::to_string(s.median_attitude).substr(0, 5)).c_str() : "–");
    out += line;
  };
  for (const std::string& label : labels(outcomes)) row(label, summarise(outcomes, label));
  row("**all**", summarise(outcomes));
  return out;
}

}  // namespace vision_set
