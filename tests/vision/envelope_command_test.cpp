// `alight envelope --quick`: the CSV's rows, their errors, the summary and the plots.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

int alight(const std::string& args) {
  const int status = std::system((std::string(ALIGHT_BIN) + " " + args).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct Row {
  std::string method;
  double range = 0, elevation = 0, azimuth = 0;
  int n = 0, detected = 0;
  double horizontal = 0, vertical = 0, attitude = 0;
};

std::vector<Row> read_csv(const fs::path& path, std::string& header) {
  std::ifstream in(path);
  std::getline(in, header);
  std::vector<Row> rows;
  for (std::string line; std::getline(in, line);) {
    std::stringstream ss(line);
    std::vector<std::string> f;
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() != 9) continue;
    rows.push_back({f[0], std::stod(f[1]), std::stod(f[2]), std::stod(f[3]), std::stoi(f[4]),
                    std::stoi(f[5]), std::stod(f[6]), std::stod(f[7]), std::stod(f[8])});
  }
  return rows;
}

class EnvelopeCommand : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("alight-envelope-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(EnvelopeCommand, QuickRunWritesPlausibleErrorsForBothMethods) {
  ASSERT_EQ(alight("envelope --quick --out " + dir_.string() + " >" + (dir_ / "log").string() +
                   " 2>&1"),
            0);
  std::string header;
  const auto rows = read_csv(dir_ / "envelope.csv", header);
  EXPECT_EQ(header,
            "method,range_m,elevation_deg,azimuth_deg,n,detected,horiz_rms_m,vert_rms_m,att_rms_deg");
  // 4 ranges × 3 elevations × 3 azimuths, by each method.
  ASSERT_EQ(rows.size(), 72u);
  for (const char* method : {"paper", "rendered"}) {
    int at_5m = 0;
    for (const Row& r : rows) {
      if (r.method != method) continue;
      ASSERT_GT(r.n, 0);
      if (r.detected == 0) continue;
      EXPECT_TRUE(std::isfinite(r.horizontal) && std::isfinite(r.vertical) &&
                  std::isfinite(r.attitude));
      // Under 10 % of the range (a wrong pose, as the project counts one) and 5°, even
      // at 20 m where the paper's three ellipses sometimes take the mirrored tilt.
      EXPECT_LT(r.horizontal, 0.1 * r.range) << method << " " << r.range << " m";
      EXPECT_LT(r.vertical, 0.1 * r.range) << method << " " << r.range << " m";
      EXPECT_LT(r.attitude, 5.0) << method << " " << r.range << " m";
      if (r.range == 5) {
        ++at_5m;
        EXPECT_EQ(r.detected, r.n) << method << " at 5 m, " << r.elevation << "°";
        EXPECT_LT(r.horizontal, 0.05);
        EXPECT_GT(r.horizontal, 0) << "no noise at all: the errors are not measured";
      }
    }
    EXPECT_EQ(at_5m, 9) << method;
  }
  std::ifstream in(dir_ / "envelope_summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["false_detections"], 0);
  EXPECT_GT(summary["no_pad_frames"].get<int>(), 0);
  EXPECT_GE(summary["rendered"]["detection_rate"].get<double>(), 0.95);
  for (const char* png : {"envelope_position.png", "envelope_attitude.png"})
    EXPECT_GT(fs::exists(dir_ / png) ? fs::file_size(dir_ / png) : 0, 1000u) << png;
}

TEST_F(EnvelopeCommand, RejectsAnUnknownOption) {
  EXPECT_EQ(alight("envelope --bogus >/dev/null 2>&1"), 2);
  EXPECT_EQ(alight("envelope --help >/dev/null 2>&1"), 0);
}

TEST_F(EnvelopeCommand, RejectsNumbersThatAreNotFiniteBeforeAnyWork) {
  for (const char* option : {"--edge-rms-px nan", "--edge-rms-px 1e300", "--samples 0", "--frames 100000000"})
    EXPECT_EQ(alight(std::string("envelope --no-plots --out ") + (dir_ / "e").string() + " " + option +
                     " >/dev/null 2>&1"),
              2)
        << option;
  EXPECT_FALSE(fs::exists(dir_ / "e"));
}

}  // namespace
