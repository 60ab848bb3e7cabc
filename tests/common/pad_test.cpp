#include <landing/pad.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using landing::Pad;

Pad witas5() {
  std::string error;
  auto pad = Pad::load(ALIGHT_SOURCE_DIR "/pads/witas5.xml", error);
  EXPECT_TRUE(pad) << error;
  return *pad;
}

TEST(Pad, DefaultPadMatchesPadMd) {
  Pad pad = witas5();
  EXPECT_EQ(pad.name(), "witas5");
  ASSERT_EQ(pad.triplets().size(), 5u);
  const double radii[] = {0.02, 0.04, 0.08, 0.16, 0.32};
  for (int k = 0; k < 5; ++k) {
    const auto& t = pad.triplets()[k];
    EXPECT_DOUBLE_EQ(t.disc_radius, radii[k]);
    EXPECT_DOUBLE_EQ(t.side, 4 * radii[k]);
    EXPECT_NEAR(t.circumradius, 4 * radii[k] / std::sqrt(3.0), 1e-12);
    for (int j = 0; j < 3; ++j) {
      double phi =
          std::numbers::pi / 2 + j * 2 * std::numbers::pi / 3 + (k % 2 ? std::numbers::pi / 3 : 0);
      EXPECT_NEAR(t.discs[j].center.x(), t.circumradius * std::cos(phi), 1e-12);
      EXPECT_NEAR(t.discs[j].center.y(), t.circumradius * std::sin(phi), 1e-12);
    }
  }
  // Disc 0 of triplet 0 lies on +y; the codes of PAD.md; inner radii.
  EXPECT_NEAR(pad.triplets()[0].discs[0].center.x(), 0, 1e-12);
  EXPECT_GT(pad.triplets()[0].discs[0].center.y(), 0);
  EXPECT_EQ(pad.triplets()[2].codes, (std::array<int, 3>{2, 1, 0}));
  EXPECT_NEAR(pad.triplets()[2].discs[0].inner_radius, 0.55 * 0.08, 1e-12);
  EXPECT_EQ(pad.triplets()[4].discs[1].inner_radius, 0.0);
  EXPECT_NEAR(pad.extent(), 1.059, 5e-4);
}

TEST(Pad, NarrowestGapEqualsTheSmallerRadius) {
  auto discs = witas5().discs();
  for (size_t a = 0; a < discs.size(); ++a) {
    double narrowest = INFINITY;
    for (size_t b = 0; b < discs.size(); ++b)
      if (a != b)
        narrowest = std::min(narrowest, ((discs[a].center - discs[b].center).norm() - discs[a].radius - discs[b].radius) /
                                            std::min(discs[a].radius, discs[b].radius));
    EXPECT_GE(narrowest, 1.0 - 1e-9) << "disc " << a;
  }
}

std::string load_error(const std::string& xml) {
  std::string error;
  EXPECT_FALSE(Pad::parse(xml, "p.xml", error));
  return error;
}

TEST(Pad, RejectsBadPadsClearly) {
  const std::string head = R"(<pad name="x" size_m="2.2" inner_ratios="0 0.3 0.55">)";
  EXPECT_EQ(load_error(head + R"(
    <triplet disc_radius_m="0.1" side_m="0.3" rotation_deg="0" codes="1 0 0"/>
    <triplet disc_radius_m="0.1" side_m="0.35" rotation_deg="0" codes="2 0 0"/></pad>)"),
            "p.xml: disc 0 of triplet 0 overlaps disc 0 of triplet 1");
  EXPECT_EQ(load_error(head + R"(
    <triplet disc_radius_m="0.1" side_m="0.4" rotation_deg="0" codes="1 1 1"/></pad>)"),
            "p.xml:2: <triplet>: codes 1 1 1 read the same after a rotation: disc 0 could not be told apart");
  EXPECT_EQ(load_error(head + R"(
    <triplet disc_radius_m="0.02" side_m="0.08" rotation_deg="0" codes="1 0 0"/>
    <triplet disc_radius_m="0.08" side_m="0.32" rotation_deg="0" codes="0 1 0"/></pad>)"),
            "p.xml:3: <triplet>: its codes are those of triplet 0 up to rotation: the two could not be told apart");
  EXPECT_EQ(load_error(head + R"(
    <triplet disc_radius_m="0.02" side_m="0.08" rotation_deg="0" codes="1 0 0" colour="red"/></pad>)"),
            "p.xml:2: <triplet>: unknown attribute 'colour' (allowed: disc_radius_m, side_m, rotation_deg, codes)");
  EXPECT_EQ(load_error(head + R"(<disc/></pad>)"), "p.xml:1: unknown element <disc> (allowed in <pad>: triplet)");
  EXPECT_EQ(load_error(head + R"(
    <triplet disc_radius_m="0.02" side_m="0.08" rotation_deg="0" codes="3 0 0"/></pad>)"),
            "p.xml:2: <triplet>: code 3 is not an index into inner_ratios");
  EXPECT_EQ(load_error(R"(<pad name="x" size_m="0.5" inner_ratios="0 0.3">
    <triplet disc_radius_m="0.32" side_m="1.28" rotation_deg="0" codes="1 0 0"/></pad>)"),
            "p.xml: the discs reach 1.05901 m from the centre, beyond the 0.5 m square");
  std::string error;
  EXPECT_FALSE(Pad::load("/nonexistent/pad.xml", error));
  EXPECT_EQ(error, "/nonexistent/pad.xml: cannot read pad file: No such file or directory");
}

TEST(Pad, RefusesEndlessFilesAbsurdSizesAndTooManyTriplets) {
  std::string error;
  EXPECT_FALSE(Pad::load("/dev/zero", error));
  EXPECT_EQ(error, "/dev/zero: cannot read pad file: a character device, not a file");
  EXPECT_EQ(load_error(R"(<pad name="x" size_m="1e300" inner_ratios="0 0.3">
    <triplet disc_radius_m="0.02" side_m="0.08" rotation_deg="0" codes="1 0 0"/></pad>)"),
            "p.xml:1: <pad>: size_m: 1e+300 is out of range (0, 100] m");
  EXPECT_EQ(load_error(R"(<pad name="x" size_m="2" inner_ratios="0 0.3">
    <triplet disc_radius_m="0" side_m="0.08" rotation_deg="0" codes="1 0 0"/></pad>)"),
            "p.xml:2: <triplet>: disc_radius_m: 0 is out of range (0, 100] m");
  // 9880 triplets of distinct codes stop at the limit, at once.
  std::string ratios = "0";
  for (int i = 1; i < 40; ++i) ratios += " " + std::to_string(0.02 * i);
  std::string many = R"(<pad name="x" size_m="100" inner_ratios=")" + ratios + R"(">)";
  for (int a = 0; a < 40; ++a)  // codes a < b < c: no two alike under rotation
    for (int b = a + 1; b < 40; ++b)
      for (int c = b + 1; c < 40; ++c)
        many += "\n<triplet disc_radius_m=\"0.001\" side_m=\"0.004\" rotation_deg=\"0\" codes=\"" + std::to_string(a) +
                " " + std::to_string(b) + " " + std::to_string(c) + "\"/>";
  many += "</pad>";
  const std::string err = load_error(many);
  EXPECT_NE(err.find("a pad has at most 64 triplets"), std::string::npos) << err;
}

}  // namespace
