// `alight render` and `alight pad`: the files they write, and their errors.

#include "test_scenes.hpp"

#include <tinyxml2.h>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace {

struct Command {
  int exit_code;
  std::string out, err;
};

class Commands : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "alight-commands-XXXXXX").string();
    ASSERT_TRUE(mkdtemp(tmpl.data()));
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }

  Command alight(const std::string& args) const {
    const std::string out = dir_ + "/stdout", err = dir_ + "/stderr";
    const int status =
        std::system((std::string(ALIGHT_BIN) + " " + args + " >" + out + " 2>" + err).c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(out), read(err)};
  }
  static std::string read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::string dir_;
};

const std::string kCamera = ALIGHT_SOURCE_DIR "/cameras/default_384x288.yaml";

TEST_F(Commands, RenderWritesTheFrameOfThePose) {
  // Looking straight down from 4 m (rvec π about x).
  const Command c =
      alight("render --camera " + kCamera + " --rvec 3.14159265,0,0 --tvec 0,0,4 --seed 3 --out " +
             dir_ + "/frame.png");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const cv::Mat img = cv::imread(dir_ + "/frame.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.type(), CV_8UC1);
  EXPECT_EQ(img.cols, 384);
  EXPECT_EQ(img.rows, 288);
  // Where the camera model puts the solid disc 4.1 centre: dark; a white spot of the pad: bright.
  const landing::CameraModel camera = camtest::default_camera();
  const sim_camera::CameraPose pose =
      sim_camera::CameraPose::from_rvec_tvec({3.14159265, 0, 0}, {0, 0, 4});
  auto at = [&](double x, double y) {
    const auto px = camera.project(pose.R_c_p * Eigen::Vector3d(x, y, 0) + pose.t_c_p);
    return static_cast<int>(img.at<uint8_t>(static_cast<int>(std::lround(px->y())),
                                            static_cast<int>(std::lround(px->x()))));
  };
  EXPECT_LT(at(-0.64, -0.37), 15);
  EXPECT_GT(at(0.9, 0.1), 110);
  EXPECT_LT(at(0.9, 0.1), 150);  // 129 DN at the default 4 ms, 45° sun
  // Negative values parse (a turn by −π is the same view).
  ASSERT_EQ(
      alight("render --camera " + kCamera +
             " --rvec -3.14159265,0,0 --tvec -0,-0,4 --seed 3 --out " + dir_ + "/negative.png")
          .exit_code,
      0);
  EXPECT_LE(cv::norm(img, cv::imread(dir_ + "/negative.png", cv::IMREAD_GRAYSCALE), cv::NORM_INF),
            1);
  // A longer shutter brightens it; snow is brighter than grass.
  ASSERT_EQ(alight("render --camera " + kCamera +
                   " --rvec 3.14159265,0,0 --tvec 0,0,4 --shutter-ms 6 --ground snow "
                   "--out " +
                   dir_ + "/snow.png")
                .exit_code,
            0);
  const cv::Mat snow = cv::imread(dir_ + "/snow.png", cv::IMREAD_GRAYSCALE);
  EXPECT_GT(snow.at<uint8_t>(5, 5), img.at<uint8_t>(5, 5) + 60);
}

TEST_F(Commands, RenderIsDeterministicForASeed) {
  const std::string args =
      "render --camera " + kCamera + " --rvec 2.5,0.2,0.1 --tvec 0.1,0.2,6 --out ";
  ASSERT_EQ(alight(args + dir_ + "/a.png --seed 5").exit_code, 0);
  ASSERT_EQ(alight(args + dir_ + "/b.png --seed 5").exit_code, 0);
  ASSERT_EQ(alight(args + dir_ + "/c.png --seed 6").exit_code, 0);
  const cv::Mat a = cv::imread(dir_ + "/a.png", cv::IMREAD_GRAYSCALE),
                b = cv::imread(dir_ + "/b.png", cv::IMREAD_GRAYSCALE),
                c = cv::imread(dir_ + "/c.png", cv::IMREAD_GRAYSCALE);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0);
}

TEST_F(Commands, RenderRejectsBadInputClearly) {
  const std::string pose = " --rvec 3.14,0,0 --tvec 0,0,4 --out " + dir_ + "/x.png";
  // Usage errors: 2.
  Command c =
      alight("render --camera " + kCamera + " --rvec 1,2 --tvec 0,0,4 --out " + dir_ + "/x.png");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("--rvec"), std::string::npos) << c.err;
  c = alight("render --camera " + kCamera + " --rvec 3.14,0,0 --tvec 0,zero,4 --out " + dir_ +
             "/x.png");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("--tvec"), std::string::npos) << c.err;
  EXPECT_EQ(alight("render --camera " + kCamera + " --rvec 3.14,0,0 --tvec 0,0,4").exit_code,
            2);  // no --out
  EXPECT_EQ(alight("render --camera " + kCamera + pose + " --ground mud").exit_code, 2);
  EXPECT_EQ(alight("render --camera " + kCamera + pose + " --shutter-ms -1").exit_code, 2);
  EXPECT_EQ(alight("render --help").exit_code, 0);
  // Bad files: 1, naming the file.
  c = alight("render --camera " + dir_ + "/none.yaml" + pose);
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("none.yaml"), std::string::npos) << c.err;
  std::ofstream(dir_ + "/bad.yaml")
      << "%YAML:1.0\n---\nimage_width: 384\nimage_height: 288\ncamera_matrix: 3\n";
  c = alight("render --camera " + dir_ + "/bad.yaml" + pose);
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("bad.yaml"), std::string::npos) << c.err;
  std::ofstream(dir_ + "/bad_pad.xml")
      << "<pad name=\"p\" size_m=\"2\" inner_ratios=\"0 0.3\"><disc/></pad>";
  c = alight("render --camera " + kCamera + " --pad " + dir_ + "/bad_pad.xml" + pose);
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("bad_pad.xml:1"), std::string::npos) << c.err;
  c = alight("render --camera " + kCamera + " --rvec 3.14,0,0 --tvec 0,0,4 --out " + dir_ +
             "/no/such/dir/x.png");
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("x.png"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(dir_ + "/x.png"));
}

TEST_F(Commands, RenderRefusesNumbersThatAreNotFinite) {
  const std::string pose = " --rvec 3.14,0,0 --tvec 0,0,4 --out " + dir_ + "/x.png";
  for (const char* option : {"--shutter-ms", "--gain", "--sun-azimuth-deg", "--sun-elevation-deg"}) {
    const Command c = alight("render --camera " + kCamera + pose + " " + option + " nan");
    EXPECT_EQ(c.exit_code, 2) << option << ": " << c.err;
    EXPECT_NE(c.err.find(std::string(option) + ": 'nan' is not a finite number"), std::string::npos) << c.err;
  }
  EXPECT_FALSE(fs::exists(dir_ + "/x.png"));
}

TEST_F(Commands, PadRefusesAPadOfAbsurdSizeInsteadOfWritingACorruptDrawing) {
  std::ofstream(dir_ + "/huge.xml") << R"(<pad name="p" size_m="1e300" inner_ratios="0 0.3">)"
                                    << R"(<triplet disc_radius_m="0.02" side_m="0.08" rotation_deg="0" codes="1 0 0"/></pad>)";
  const Command c = alight("pad --pad " + dir_ + "/huge.xml --out " + dir_ + "/pad.svg");
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("huge.xml:1: <pad>: size_m: 1e+300 is out of range (0, 100] m"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(dir_ + "/pad.svg"));
  const Command w = alight("pad --out " + dir_ + "/no/pad.svg");
  EXPECT_EQ(w.exit_code, 1);
  EXPECT_NE(w.err.find("no/pad.svg: cannot write the drawing: No such file or directory"), std::string::npos) << w.err;
}

/// The parsed drawing: circles by fill, and the root's size attributes.
struct Drawing {
  std::string width, height, view_box, text;
  std::vector<std::array<double, 3>> black, white;  // cx, cy, r [mm]
};

Drawing parse_svg(const std::string& path) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << path;
  Drawing d;
  const tinyxml2::XMLElement* svg = doc.RootElement();
  if (!svg) return d;
  EXPECT_STREQ(svg->Name(), "svg");
  d.width = svg->Attribute("width");
  d.height = svg->Attribute("height");
  d.view_box = svg->Attribute("viewBox");
  // Walk every element; a circle's fill is its own or its group's.
  std::function<void(const tinyxml2::XMLElement*, std::string)> walk =
      [&](const tinyxml2::XMLElement* e, std::string fill) {
        if (e->Attribute("fill")) fill = e->Attribute("fill");
        if (std::string(e->Name()) == "circle") {
          std::array<double, 3> c{e->DoubleAttribute("cx"), e->DoubleAttribute("cy"),
                                  e->DoubleAttribute("r")};
          (fill == "#000000" ? d.black : d.white).push_back(c);
        }
        if (std::string(e->Name()) == "text" && e->GetText())
          d.text += std::string(e->GetText()) + "\n";
        for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
          walk(c, fill);
      };
  walk(svg, "");
  return d;
}

TEST_F(Commands, PadWritesAPrintableDrawingAtOneToOne) {
  const Command c = alight("pad --out " + dir_ + "/pad.svg");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const Drawing d = parse_svg(dir_ + "/pad.svg");
  // Millimetres: width/height "…mm", the viewBox in the same numbers.
  ASSERT_GT(d.width.size(), 2u);
  EXPECT_EQ(d.width.substr(d.width.size() - 2), "mm");
  EXPECT_EQ(d.height.substr(d.height.size() - 2), "mm");
  const double w = std::stod(d.width), h = std::stod(d.height);
  EXPECT_EQ(d.view_box, "0 0 " + d.width.substr(0, d.width.size() - 2) + " " +
                            d.height.substr(0, d.height.size() - 2));
  EXPECT_GT(w, 2200);
  EXPECT_GT(h, 2200);
  // One circle per black disc and per white inner disc, as the pad file says:
  // 15 discs, and the codes of PAD.md give 1 + 2 + 2 + 2 + 1 = 8 inner discs.
  const landing::Pad pad = camtest::default_pad();
  int inner = 0;
  for (const auto& disc : pad.discs()) inner += disc.inner_radius > 0;
  EXPECT_EQ(inner, 8);
  ASSERT_EQ(d.black.size(), 15u);
  ASSERT_EQ(d.white.size(), 8u);
  // At 1:1: the discs' centres and radii in mm, with pad +y up the page.
  const auto discs = pad.discs();
  for (size_t i = 0; i < discs.size(); ++i)
    EXPECT_NEAR(d.black[i][2], 1000 * discs[i].radius, 1e-3);
  const double dx = d.black[0][0] - d.black[3][0], dy = d.black[0][1] - d.black[3][1];
  EXPECT_NEAR(dx, 1000 * (discs[0].center.x() - discs[3].center.x()), 1e-2);
  EXPECT_NEAR(dy, -1000 * (discs[0].center.y() - discs[3].center.y()), 1e-2);
  EXPECT_NE(d.text.find("witas5"), std::string::npos) << d.text;
  EXPECT_NE(d.text.find("2200 mm"), std::string::npos) << d.text;
  EXPECT_NE(d.text.find("500 mm"), std::string::npos) << d.text;  // the scale bar's label
  const std::string svg = read(dir_ + "/pad.svg");
  EXPECT_NE(svg.find("id=\"square\""), std::string::npos);
  EXPECT_NE(svg.find("id=\"scale_bar\""), std::string::npos);
}

TEST_F(Commands, PadFollowsThePadFileAndRejectsBadOnes) {
  std::ofstream(dir_ + "/small.xml")
      << R"(<pad name="small&amp;co" size_m="0.5" inner_ratios="0 0.4">
  <triplet disc_radius_m="0.03" side_m="0.12" rotation_deg="0" codes="1 0 0"/>
  <triplet disc_radius_m="0.06" side_m="0.24" rotation_deg="60" codes="1 1 0"/>
</pad>)";
  ASSERT_EQ(alight("pad --pad " + dir_ + "/small.xml --out " + dir_ + "/small.svg").exit_code, 0);
  const Drawing d = parse_svg(dir_ + "/small.svg");
  EXPECT_EQ(d.black.size(), 6u);
  EXPECT_EQ(d.white.size(), 3u);
  EXPECT_NE(d.text.find("small&co"), std::string::npos);
  EXPECT_NE(d.text.find("500 mm"), std::string::npos);
  Command c = alight("pad --pad " + dir_ + "/none.xml --out " + dir_ + "/x.svg");
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("none.xml"), std::string::npos) << c.err;
  std::ofstream(dir_ + "/bad.xml") << "<pad name=\"p\" size_m=\"-2\" inner_ratios=\"0 0.3\"/>";
  c = alight("pad --pad " + dir_ + "/bad.xml --out " + dir_ + "/x.svg");
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("bad.xml:1"), std::string::npos) << c.err;
  EXPECT_EQ(alight("pad").exit_code, 2);
  c = alight("pad --out " + dir_ + "/no/such/dir/x.svg");
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("x.svg"), std::string::npos) << c.err;
}

}  // namespace
