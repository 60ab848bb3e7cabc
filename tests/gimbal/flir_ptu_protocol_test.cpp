// The FLIR (Directed Perception) PTU protocol alone: replies, lines in pieces,
// positions and angles; and the MAVLink gimbal's attitude both ways.

#include <gimbal/flir_ptu_protocol.hpp>
#include <gimbal/gimbal_attitude.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace gimbal {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

std::span<const uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

TEST(FlirPtuProtocol, RepliesAsTheManualsShowThem) {
  // Terse, verbose, after an echo of the command, refused, limits hit.
  auto r = parse_ptu_reply("* 22");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, PtuReply::Kind::kOk);
  EXPECT_EQ(r->number, 22);
  r = parse_ptu_reply("PP * Current pan position is -500");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->number, -500);
  r = parse_ptu_reply("* 185.1428 seconds arc per Pan position");
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r->number, 185.1428, 1e-9);
  r = parse_ptu_reply("*");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, PtuReply::Kind::kOk);
  EXPECT_FALSE(r->number);
  r = parse_ptu_reply("PP3200 ! Maximum allowable Pan position is 3090");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, PtuReply::Kind::kError);
  EXPECT_EQ(r->text, "Maximum allowable Pan position is 3090");
  EXPECT_EQ(parse_ptu_reply("!P")->kind, PtuReply::Kind::kPanLimit);
  EXPECT_EQ(parse_ptu_reply("!T ")->kind, PtuReply::Kind::kTiltLimit);
  EXPECT_EQ(parse_ptu_reply("! Pan axis limit")->kind, PtuReply::Kind::kError);
  EXPECT_FALSE(parse_ptu_reply("Pan-Tilt Controller v2.12"));
  EXPECT_FALSE(parse_ptu_reply(""));
}

TEST(FlirPtuProtocol, LinesInAnyPieces) {
  PtuLineReader reader;
  std::string line;
  reader.feed(bytes("* 1"));
  EXPECT_FALSE(reader.next(line));
  reader.feed(bytes("2\r\n* 3\n"));
  ASSERT_TRUE(reader.next(line));
  EXPECT_EQ(line, "* 12");
  ASSERT_TRUE(reader.next(line));
  EXPECT_EQ(line, "* 3");
  EXPECT_FALSE(reader.next(line));
  // A line that never ends (a wrong baud rate) is thrown away, not kept growing.
  reader.feed(bytes(std::string(1000, 'x')));
  EXPECT_EQ(reader.discarded(), 1000u);
  reader.feed(bytes("* 4\n"));
  ASSERT_TRUE(reader.next(line));
  EXPECT_EQ(line, "* 4");
}

TEST(FlirPtuProtocol, PositionsAndAngles) {
  // The PTU-D46's 185.1428″ a position: 0.0514°; upright, positive positions
  // pan left and tilt up: our pan right and tilt down are negative positions.
  PtuAxis pan{.rad_per_position = arcsec_to_rad(185.1428), .sign = -1, .offset_rad = 0,
              .min_position = -3090, .max_position = 3090};
  EXPECT_NEAR(pan.angle(1000) / kDeg, -51.4286, 1e-4);
  bool clamped = true;
  EXPECT_EQ(pan.position(-21.3 * kDeg, clamped), 414);  // 21.3° left: 414 positions (the manual's 828 at 92.57″)
  EXPECT_FALSE(clamped);
  EXPECT_EQ(pan.position(200 * kDeg, clamped), -3090);  // beyond the unit's limit
  EXPECT_TRUE(clamped);
  EXPECT_EQ(pan.position(NAN, clamped), 0);
  EXPECT_TRUE(clamped);
  EXPECT_NEAR(pan.min_angle() / kDeg, -158.9, 0.1);
  EXPECT_NEAR(pan.max_angle() / kDeg, 158.9, 0.1);
  // Inverted (hanging), with the tilt's zero 10° down.
  PtuAxis tilt{.rad_per_position = arcsec_to_rad(46.2857), .sign = 1, .offset_rad = 10 * kDeg,
               .min_position = -3500, .max_position = 3000};
  EXPECT_NEAR(tilt.angle(0) / kDeg, 10, 1e-12);
  const long p = tilt.position(40 * kDeg, clamped);
  EXPECT_FALSE(clamped);
  EXPECT_NEAR(tilt.angle(p) / kDeg, 40, 46.2857 / 3600 / 2 + 1e-9);  // to half a position
  EXPECT_EQ(ptu_command("PP", -500), "PP-500 ");
  EXPECT_EQ(ptu_query("PR"), "PR ");
}

TEST(GimbalAttitude, PanAndTiltThroughTheGimbalsQuaternion) {
  for (const auto [pan, tilt] : {std::pair{0.0, 0.0}, {30.0, 60.0}, {-120.0, 85.0}, {170.0, -10.0}}) {
    const Eigen::Quaterniond q = gimbal_attitude(pan * kDeg, tilt * kDeg);
    mavlink::GimbalDeviceAttitudeStatus s;
    s.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
    s.flags = mavlink::kGimbalYawInVehicleFrame;
    s.angular_velocity_x = s.angular_velocity_y = s.angular_velocity_z = NAN;
    const std::optional<PanTilt> back = pan_tilt_of(s);
    ASSERT_TRUE(back);
    EXPECT_NEAR(back->pan / kDeg, pan, 1e-4);
    EXPECT_NEAR(back->tilt / kDeg, tilt, 1e-4);
    EXPECT_EQ(back->pan_rate, 0);  // NaN rates: none known
    // The optical axis where landing::R_b_c puts it: pan about z, then down by the tilt.
    const Eigen::Vector3d axis = q * Eigen::Vector3d::UnitX();
    EXPECT_NEAR(axis.z(), std::sin(tilt * kDeg), 1e-9);
  }
  // Rates: yaw about z; pitch about the turned y (pitch up: tilt up, negative).
  mavlink::GimbalDeviceAttitudeStatus s;
  const Eigen::Quaterniond q = gimbal_attitude(std::numbers::pi / 2, 0);
  s.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
  s.angular_velocity_x = -0.5f;  // the turned y axis points to -x: pitching up at 0.5 rad/s
  s.angular_velocity_y = 0;
  s.angular_velocity_z = 0.25f;
  std::optional<PanTilt> r = pan_tilt_of(s);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->pan_rate, 0.25, 1e-6);
  EXPECT_NEAR(r->tilt_rate, -0.5, 1e-6);
  // From north, with the vehicle's heading 90° east of it: taken back.
  s.flags = mavlink::kGimbalYawInEarthFrame;
  s.delta_yaw = static_cast<float>(std::numbers::pi / 2);
  r = pan_tilt_of(s);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->pan, 0, 1e-6);
  s.delta_yaw = NAN;  // from north, the heading unknown: unusable
  EXPECT_FALSE(pan_tilt_of(s));
  s.flags = mavlink::kGimbalYawInVehicleFrame | mavlink::kGimbalPitchLock;
  EXPECT_TRUE(pan_tilt_of(s)->horizon_locked);
  s.q = {NAN, 0, 0, 0};
  EXPECT_FALSE(pan_tilt_of(s));
  s.q = {0, 0, 0, 0};
  EXPECT_FALSE(pan_tilt_of(s));
}

}  // namespace
}  // namespace gimbal
