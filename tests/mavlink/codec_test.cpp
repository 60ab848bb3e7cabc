// MAVLink framing and messages: checksums, CRC_EXTRA, truncation, the parser
// on whole, split, corrupted, foreign, MAVLink 1 and signed frames.

#include <mavlink/codec.hpp>
#include <mavlink/dialect.hpp>
#include <mavlink/messages.hpp>
#include <mavlink/signing.hpp>
#include <mavlink/transport.hpp>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <set>

#include <random>
#include <vector>

namespace mavlink {
namespace {

std::vector<uint8_t> bytes_of(const auto& message, uint8_t seq = 0, uint8_t system = 1,
                              uint8_t component = 1) {
  std::array<uint8_t, kMaxFrame> out;
  const size_t n = encode(message, seq, system, component, out);
  return {out.begin(), out.begin() + static_cast<ptrdiff_t>(n)};
}

std::vector<Frame> parse_all(Parser& parser) {
  std::vector<Frame> frames;
  Frame f;
  while (parser.next(f)) frames.push_back(f);
  return frames;
}

/// Appends (or rewrites) the checksum of the MAVLink frame in `frame[0, end)`
/// of message `d`: for frames built or changed by hand.
void seal(std::vector<uint8_t>& frame, size_t end, const Definition& d) {
  uint16_t crc = crc_accumulate(kCrcInit, std::span<const uint8_t>(frame.data() + 1, end - 1));
  const uint8_t extra = crc_extra(d);
  crc = crc_accumulate(crc, std::span<const uint8_t>(&extra, 1));
  frame.resize(std::max(frame.size(), end + 2));
  frame[end] = crc & 0xff;
  frame[end + 1] = crc >> 8;
}

HighresImu sample_imu() {
  HighresImu m;
  m.time_usec = 123456789012ull;
  m.acc = {0.25f, -0.5f, -9.81f};
  m.gyro = {0.01f, -0.02f, 0.03f};
  m.mag = {0.2f, 0.0f, 0.4f};
  m.abs_pressure = 1013.25f;
  m.temperature = 21.5f;
  m.fields_updated = HighresImu::kAccel | HighresImu::kGyro;
  m.imu = 1;
  return m;
}

TEST(MavlinkCrc, CheckValueOfTheStandard) {
  // CRC-16/MCRF4XX of "123456789" is 0x6F91 (the catalogue's check value).
  EXPECT_EQ(crc_accumulate(kCrcInit, std::string_view("123456789")), 0x6F91);
}

TEST(MavlinkCrc, CrcExtraDependsOnEveryFieldOfTheDefinition) {
  // (The published values themselves are static_asserts in messages.hpp.)
  const uint8_t right = crc_extra(LandingTarget::kDefinition);
  std::vector<Field> fields(std::begin(LandingTarget::kFields), std::end(LandingTarget::kFields));
  std::swap(fields[1], fields[2]);  // angle_y before angle_x
  EXPECT_NE(crc_extra("LANDING_TARGET", fields), right);
  fields = {std::begin(HighresImu::kFields), std::end(HighresImu::kFields)};
  EXPECT_NE(crc_extra("HIGHRES_IMU", fields), right);
  fields[0].type = "uint32_t";
  EXPECT_NE(crc_extra("HIGHRES_IMU", fields), crc_extra(HighresImu::kDefinition));
  const Field array[] = {{"float", "q", 4}}, scalar[] = {{"float", "q"}};
  EXPECT_NE(crc_extra("X", array), crc_extra("X", scalar));
}

TEST(MavlinkDialect, TheCommonDialectAsPublished) {
  // The table the build made of mavlink-mappings: the whole dialect, by rising id.
  EXPECT_EQ(common_dialect_source().substr(0, 17), "mavlink-mappings ");
  ASSERT_GE(common_dialect().size(), 220u);
  for (size_t i = 1; i < common_dialect().size(); ++i)
    EXPECT_LT(common_dialect()[i - 1].definition.id, common_dialect()[i].definition.id);
  // CRC_EXTRA computed from the published fields is the published one, for every message.
  for (const PublishedMessage& m : common_dialect())
    EXPECT_EQ(crc_extra(m.definition), m.crc_extra) << m.definition.name;
  const PublishedMessage* status = find_published(285);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->definition.name, "GIMBAL_DEVICE_ATTITUDE_STATUS");
  EXPECT_EQ(status->definition.base_length, 40);
  EXPECT_EQ(status->definition.length, 49);
  EXPECT_EQ(status->crc_extra, 137);
  EXPECT_EQ(find_published(12345), nullptr);
  // alight's own messages as the dialect has them (the build holds them so too).
  for (const Definition& d :
       {Heartbeat::kDefinition, Attitude::kDefinition, LocalPositionNed::kDefinition,
        HighresImu::kDefinition, Timesync::kDefinition, SetAttitudeTarget::kDefinition,
        LandingTarget::kDefinition}) {
    const PublishedMessage* p = find_published(d.id);
    ASSERT_TRUE(p) << d.name;
    EXPECT_EQ(p->definition.name, d.name);
    EXPECT_EQ(p->definition.base_length, d.base_length) << d.name;
    EXPECT_EQ(p->definition.length, d.length) << d.name;
    EXPECT_EQ(p->crc_extra, crc_extra(d)) << d.name;
  }
  // A parser with the whole dialect reads a message alight has no struct for.
  const Registry all = common_dialect_registry();
  std::array<uint8_t, 255> payload{};
  payload[0] = 7;
  std::array<uint8_t, kMaxFrame> frame;
  const Definition& sys_status = find_published(1)->definition;
  const size_t n = encode(sys_status, 3, 1, 1, std::span<const uint8_t>(payload.data(), sys_status.length), frame);
  Parser parser(all);
  parser.feed(std::span<const uint8_t>(frame.data(), n));
  const std::vector<Frame> frames = parse_all(parser);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 1u);
  EXPECT_EQ(frames[0].payload.size(), sys_status.length);
}

TEST(MavlinkParser, FramesOfUnknownIdsToldByNumber) {
  // A message no dialect here has (id 12345), whole, between two known ones;
  // and a false start marker in noise that does not end where a frame could.
  const Field fields[] = {{"uint32_t", "x"}};
  const Definition foreign{12345, "FOREIGN", fields, 4, 4};
  std::array<uint8_t, kMaxFrame> frame;
  const std::array<uint8_t, 4> payload{1, 2, 3, 4};
  const size_t n = encode(foreign, 0, 9, 8, payload, frame);
  std::vector<uint8_t> bytes = bytes_of(Heartbeat{});
  bytes.insert(bytes.end(), frame.begin(), frame.begin() + static_cast<ptrdiff_t>(n));
  const std::vector<uint8_t> after = bytes_of(Heartbeat{}, 1);
  bytes.insert(bytes.end(), after.begin(), after.end());
  const Registry known = common_dialect_registry();
  Parser parser(known, Framing::kDatagrams);
  parser.feed(bytes);
  const std::vector<uint8_t> noise{0xfd, 4, 0, 0, 0, 1, 1, 0x39, 0x30, 0, 9, 9, 9};
  parser.feed(noise);
  EXPECT_EQ(parse_all(parser).size(), 2u);
  ASSERT_EQ(parser.unknown_frames().size(), 1u);
  EXPECT_EQ(parser.unknown_frames()[0].id, 12345u);
  EXPECT_EQ(parser.unknown_frames()[0].system, 9);
  EXPECT_EQ(parser.unknown_frames()[0].component, 8);
  EXPECT_EQ(parser.unknown_frames()[0].count, 1u);
}

TEST(MavlinkFrame, PackedLengthsAreTheDefinitions) {
  std::array<uint8_t, 255> buffer{};
  EXPECT_EQ(Heartbeat{}.pack(buffer), Heartbeat::kDefinition.length);
  EXPECT_EQ(HighresImu{}.pack(buffer), HighresImu::kDefinition.length);
  EXPECT_EQ(LandingTarget{}.pack(buffer), LandingTarget::kDefinition.length);
  EXPECT_EQ(Attitude{}.pack(buffer), Attitude::kDefinition.length);
  EXPECT_EQ(LocalPositionNed{}.pack(buffer), LocalPositionNed::kDefinition.length);
  EXPECT_EQ(SetAttitudeTarget{}.pack(buffer), SetAttitudeTarget::kDefinition.length);
  // The base (CRC_EXTRA's) fields end where the extensions begin.
  for (const Definition& d :
       {Heartbeat::kDefinition, Attitude::kDefinition, LocalPositionNed::kDefinition,
        HighresImu::kDefinition, SetAttitudeTarget::kDefinition, LandingTarget::kDefinition}) {
    size_t base = 0;
    for (const Field& f : d.fields) {
      const size_t size = f.type == "uint64_t" ? 8 : f.type == "float" || f.type == "uint32_t" ? 4
                          : f.type == "uint16_t"                       ? 2
                                                                       : 1;
      base += size * std::max<size_t>(f.array, 1);
    }
    EXPECT_EQ(base, d.base_length) << d.name;
  }
  // A payload cut short reads as zeros beyond its end.
  const LandingTarget t = LandingTarget::unpack(std::span<const uint8_t>(buffer.data(), 30));
  EXPECT_EQ(t.position_valid, 0);
  EXPECT_EQ(t.q[0], 0.0f);
}

TEST(MavlinkFrame, HeaderLayoutAndRoundTrip) {
  const HighresImu m = sample_imu();
  const std::vector<uint8_t> b = bytes_of(m, 7, 42, 200);
  ASSERT_GE(b.size(), 12u);
  EXPECT_EQ(b[0], 0xfd);
  EXPECT_EQ(b[1], b.size() - 12);  // payload length
  EXPECT_EQ(b[4], 7);             // seq
  EXPECT_EQ(b[5], 42);            // system
  EXPECT_EQ(b[6], 200);           // component
  EXPECT_EQ(b[7] | b[8] << 8 | b[9] << 16, 105);
  // time_usec first, little-endian; xacc after it.
  uint64_t t = 0;
  std::memcpy(&t, b.data() + 10, 8);
  EXPECT_EQ(t, m.time_usec);
  float xacc = 0;
  std::memcpy(&xacc, b.data() + 18, 4);
  EXPECT_EQ(xacc, 0.25f);

  const Registry known = common_messages();
  Parser parser(known);
  parser.feed(b);
  const std::vector<Frame> frames = parse_all(parser);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].seq, 7);
  EXPECT_EQ(frames[0].system, 42);
  EXPECT_EQ(frames[0].component, 200);
  ASSERT_EQ(frames[0].payload.size(), 63u);
  const HighresImu back = HighresImu::unpack(frames[0].payload);
  EXPECT_EQ(back.time_usec, m.time_usec);
  EXPECT_EQ(back.acc, m.acc);
  EXPECT_EQ(back.gyro, m.gyro);
  EXPECT_EQ(back.mag, m.mag);
  EXPECT_EQ(back.abs_pressure, m.abs_pressure);
  EXPECT_EQ(back.temperature, m.temperature);
  EXPECT_EQ(back.fields_updated, m.fields_updated);
  EXPECT_EQ(back.imu, 1);
}

TEST(MavlinkFrame, TrailingZerosAreCutAndRestored) {
  // LANDING_TARGET without its extensions: 30 payload bytes, not 60 (q's w = 1
  // would be sent: zero it too).
  LandingTarget t;
  t.time_usec = 5;
  t.angle_x = 0.1f;
  t.distance = 3.0f;
  t.frame = kFrameBodyFrd;
  t.q = {0, 0, 0, 0};
  const std::vector<uint8_t> b = bytes_of(t);
  EXPECT_EQ(b[1], 30);
  // With the position: the whole payload up to position_valid.
  t.x = 1;
  t.position_valid = 1;
  EXPECT_EQ(bytes_of(t)[1], 60);

  const Registry known = common_messages();
  Parser parser(known);
  parser.feed(bytes_of(t));
  std::vector<Frame> frames = parse_all(parser);
  ASSERT_EQ(frames.size(), 1u);
  LandingTarget back = LandingTarget::unpack(frames[0].payload);
  EXPECT_EQ(back.x, 1);
  EXPECT_EQ(back.position_valid, 1);
  EXPECT_EQ(back.distance, 3.0f);
  EXPECT_EQ(back.frame, kFrameBodyFrd);

  // All zero: one byte is kept.
  EXPECT_EQ(bytes_of(Heartbeat{.mavlink_version = 0})[1], 1);
}

TEST(MavlinkParser, SplitAnywhereLikeASerialLine) {
  const Registry known = common_messages();
  std::vector<uint8_t> stream;
  for (int i = 0; i < 5; ++i) {
    const std::vector<uint8_t> b = bytes_of(sample_imu(), static_cast<uint8_t>(i));
    stream.insert(stream.end(), b.begin(), b.end());
  }
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    Parser parser(known);
    std::vector<Frame> frames;
    for (size_t at = 0; at < stream.size();) {
      const size_t n = std::min<size_t>(1 + rng() % 40, stream.size() - at);
      parser.feed(std::span<const uint8_t>(stream.data() + at, n));
      at += n;
      for (Frame& f : parse_all(parser)) frames.push_back(f);
    }
    ASSERT_EQ(frames.size(), 5u) << "trial " << trial;
    for (int i = 0; i < 5; ++i) EXPECT_EQ(frames[i].seq, i);
    EXPECT_EQ(parser.counts().skipped_bytes, 0u);
    EXPECT_EQ(parser.counts().lost, 0u);
  }
}

TEST(MavlinkParser, GarbageCorruptionAndForeignMessagesAreSkipped) {
  const Registry known = common_messages();
  std::vector<uint8_t> stream = {0x00, 0x55, 0xfd};  // noise, a lone start marker
  std::vector<uint8_t> good = bytes_of(sample_imu(), 0);
  std::vector<uint8_t> bad = bytes_of(sample_imu(), 1);
  bad[20] ^= 0x40;  // a flipped bit in the payload
  // A frame of a message not known here (id 253, STATUSTEXT): skipped whole.
  std::vector<uint8_t> foreign = {0xfd, 3, 0, 0, 9, 1, 1, 253, 0, 0, 'a', 'b', 'c', 0x12, 0x34};
  for (std::vector<uint8_t>* part : {&good, &bad, &foreign, &good})
    stream.insert(stream.end(), part->begin(), part->end());
  Parser parser(known);
  parser.feed(stream);
  const std::vector<Frame> frames = parse_all(parser);
  ASSERT_EQ(frames.size(), 2u);
  // (Start markers inside the corrupt and the foreign frame may count too.)
  EXPECT_GE(parser.counts().crc_errors, 1u);
  EXPECT_GE(parser.counts().unknown, 2u);  // the lone marker and the foreign frame
  EXPECT_GE(parser.counts().skipped_bytes, 2u + bad.size() + foreign.size());
  // seq 0, then 0 again: 255 frames "lost" by the sequence's wrap (the corrupt
  // seq 1 never counted).
  EXPECT_EQ(parser.counts().lost, 255u);
}

TEST(MavlinkParser, LostFramesFromSequenceGaps) {
  const Registry known = common_messages();
  Parser parser(known);
  for (int seq : {250, 251, 254, 255, 0, 3})
    parser.feed(bytes_of(sample_imu(), static_cast<uint8_t>(seq)));
  // Another sender's sequence is its own.
  parser.feed(bytes_of(sample_imu(), 100, 2, 1));
  EXPECT_EQ(parse_all(parser).size(), 7u);
  EXPECT_EQ(parser.counts().lost, 2u + 2u);  // 252, 253 and 1, 2
}

TEST(MavlinkParser, ReadsMavlink1AndSignedFrames) {
  const Registry known = common_messages();
  // MAVLink 1 HEARTBEAT: FE len seq sys comp id payload crc.
  Heartbeat h;
  h.type = 2;
  h.autopilot = 3;  // ArduPilot
  h.custom_mode = 4;
  std::array<uint8_t, 9> payload{};
  h.pack(payload);
  std::vector<uint8_t> v1 = {0xfe, 9, 17, 1, 1, 0};
  v1.insert(v1.end(), payload.begin(), payload.end());
  seal(v1, v1.size(), Heartbeat::kDefinition);
  // A signed MAVLink 2 frame: incompat_flags bit 0 (the checksum covers it)
  // and 13 bytes of signature.
  std::vector<uint8_t> v2 = bytes_of(sample_imu(), 5);
  v2[2] = 0x01;
  seal(v2, 10 + v2[1], HighresImu::kDefinition);
  for (int i = 0; i < 13; ++i) v2.push_back(static_cast<uint8_t>(0xfd));  // start markers in it, too
  v2.insert(v2.end(), v1.begin(), v1.end());

  Parser parser(known);
  parser.feed(v1);
  parser.feed(v2);
  const std::vector<Frame> frames = parse_all(parser);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].version, 1);
  EXPECT_EQ(frames[0].seq, 17);
  const Heartbeat back = Heartbeat::unpack(frames[0].payload);
  EXPECT_EQ(back.type, 2);
  EXPECT_EQ(back.autopilot, 3);
  EXPECT_EQ(back.custom_mode, 4u);
  EXPECT_TRUE(frames[1].signed_frame);
  EXPECT_EQ(HighresImu::unpack(frames[1].payload).time_usec, sample_imu().time_usec);
  EXPECT_EQ(frames[2].version, 1);
  EXPECT_EQ(parser.counts().skipped_bytes, 0u);
}

// Over UDP a HEARTBEAT with the signed flag but no signature must not take
// 13 bytes of the next datagram as its signature: that cost the good frame in it.
TEST(MavlinkParser, ADatagramIsWholeAFrameNeverContinuesIntoTheNext) {
  const Registry known = common_messages();
  std::vector<uint8_t> unsigned_but_flagged = bytes_of(Heartbeat{}, 1);
  unsigned_but_flagged[2] = 0x01;
  seal(unsigned_but_flagged, 10 + unsigned_but_flagged[1], Heartbeat::kDefinition);
  const std::vector<uint8_t> good = bytes_of(sample_imu(), 2);

  // Fed all at once, and fed and parsed one at a time as a link reads them:
  // the ids of the frames read, and how many were cut short.
  auto read = [&](Framing framing, bool one_by_one) {
    Parser parser(known, framing);
    std::vector<uint32_t> ids;
    const std::vector<uint8_t>* datagrams[] = {&unsigned_but_flagged, &good};
    for (const std::vector<uint8_t>* datagram : datagrams) {
      parser.feed(*datagram);
      if (one_by_one)
        for (const Frame& f : parse_all(parser)) ids.push_back(f.id);
    }
    for (const Frame& f : parse_all(parser)) ids.push_back(f.id);
    return std::pair(ids, parser.counts().truncated);
  };
  const auto imu_alone = std::pair(std::vector<uint32_t>{HighresImu::kDefinition.id}, uint64_t{1});
  EXPECT_EQ(read(Framing::kDatagrams, false), imu_alone);
  EXPECT_EQ(read(Framing::kDatagrams, true), imu_alone);
  // A serial line is a stream: the frame continues into the next bytes read, as before.
  EXPECT_EQ(read(Framing::kStream, true), std::pair(std::vector<uint32_t>{Heartbeat::kDefinition.id}, uint64_t{0}));

  std::string error;
  UdpLink link;
  ASSERT_TRUE(link.open(*parse_endpoint("127.0.0.1:0"), std::nullopt, error)) << error;
  EXPECT_EQ(link.framing(), Framing::kDatagrams);
  EXPECT_EQ(SerialLink().framing(), Framing::kStream);
}

TEST(MavlinkCommand, RefusesATimeThatIsNotFinite) {
  const std::string err = testing::TempDir() + "mavlink_seconds.err";
  const int status = std::system((std::string(ALIGHT_BIN) + " mavlink --seconds nan 2>" + err).c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(err);
  const std::string said((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(said.find("--seconds: 'nan' is not a finite number"), std::string::npos) << said;
}

TEST(MavlinkParser, UnknownIncompatibilityFlagIsNotRead) {
  const Registry known = common_messages();
  std::vector<uint8_t> b = bytes_of(sample_imu());
  b[2] = 0x02;  // a flag this parser does not know, in a frame otherwise good
  seal(b, 10 + b[1], HighresImu::kDefinition);
  Parser parser(known);
  parser.feed(b);
  EXPECT_TRUE(parse_all(parser).empty());
}

TEST(MavlinkUdp, EndpointsParsedStrictly) {
  ASSERT_TRUE(parse_endpoint("127.0.0.1:14540"));
  EXPECT_EQ(to_string(*parse_endpoint("127.0.0.1:14540")), "127.0.0.1:14540");
  for (const char* bad : {"", "127.0.0.1", ":14540", "127.0.0.1:", "127.0.0.1:70000",
                          "127.0.0.1:14x", "localhost:14540", "1.2.3:5"})
    EXPECT_FALSE(parse_endpoint(bad)) << bad;
}

TEST(MavlinkUdp, RepliesToWhoeverSpokeFirst) {
  std::string error;
  UdpLink a, b;
  ASSERT_TRUE(a.open(*parse_endpoint("127.0.0.1:0"), std::nullopt, error)) << error;
  const auto to_a = parse_endpoint("127.0.0.1:" + std::to_string(a.local_port()));
  ASSERT_TRUE(b.open(*parse_endpoint("127.0.0.1:0"), to_a, error)) << error;
  const uint8_t hello[] = {1, 2, 3};
  EXPECT_FALSE(a.has_remote());
  EXPECT_FALSE(a.send(hello, error));  // nobody to send to yet
  ASSERT_TRUE(b.send(hello, error)) << error;
  std::array<uint8_t, 16> buffer{};
  long n = 0;
  int64_t arrival = 0;
  for (int i = 0; i < 1000 && n == 0; ++i) {
    n = a.receive(buffer, error, arrival);
    if (n == 0) usleep(1000);
  }
  ASSERT_EQ(n, 3);
  EXPECT_TRUE(a.has_remote());
  ASSERT_TRUE(a.send(hello, error)) << error;
  n = 0;
  for (int i = 0; i < 1000 && n == 0; ++i) {
    n = b.receive(buffer, error, arrival);
    if (n == 0) usleep(1000);
  }
  EXPECT_EQ(n, 3);
  // A port in use: a clear error.
  UdpLink c;
  EXPECT_FALSE(c.open(*to_a, std::nullopt, error));
  EXPECT_NE(error.find("127.0.0.1:" + std::to_string(a.local_port())), std::string::npos) << error;
}

TEST(MavlinkSerial, AFullLineNeverHoldsTheSender) {
  // Nobody reads the pseudo-terminal's other end: the line fills, and each
  // send returns at once or after a short wait, false, whatever it wrote.
  int master = -1, slave = -1;
  char name[128] = {};
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  SerialLink line;
  std::string error;
  ASSERT_TRUE(line.open(name, 921600, false, error)) << error;
  const std::vector<uint8_t> frame = bytes_of(sample_imu());
  const auto start = std::chrono::steady_clock::now();
  int refused = 0;
  for (int i = 0; i < 20000 && refused < 50; ++i) refused += !line.send(frame, error);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(refused, 50);
  EXPECT_LT(seconds, 5.0);
  close(master);
  close(slave);
}


// Golden frames from another implementation: node-mavlink's
// (tests/mavlink/js/golden_frames.js wrote tests/mavlink/golden_frames.txt).
namespace golden {

// Each message's fields by their MAVLink names.
template <typename V> void visit(Heartbeat& m, V&& v) {
  v("custom_mode", m.custom_mode), v("type", m.type), v("autopilot", m.autopilot);
  v("base_mode", m.base_mode), v("system_status", m.system_status), v("mavlink_version", m.mavlink_version);
}
template <typename V> void visit(Attitude& m, V&& v) {
  v("time_boot_ms", m.time_boot_ms), v("roll", m.roll), v("pitch", m.pitch), v("yaw", m.yaw);
  v("rollspeed", m.rollspeed), v("pitchspeed", m.pitchspeed), v("yawspeed", m.yawspeed);
}
template <typename V> void visit(LocalPositionNed& m, V&& v) {
  v("time_boot_ms", m.time_boot_ms), v("x", m.x), v("y", m.y), v("z", m.z);
  v("vx", m.vx), v("vy", m.vy), v("vz", m.vz);
}
template <typename V> void visit(HighresImu& m, V&& v) {
  v("time_usec", m.time_usec);
  v("xacc", m.acc[0]), v("yacc", m.acc[1]), v("zacc", m.acc[2]);
  v("xgyro", m.gyro[0]), v("ygyro", m.gyro[1]), v("zgyro", m.gyro[2]);
  v("xmag", m.mag[0]), v("ymag", m.mag[1]), v("zmag", m.mag[2]);
  v("abs_pressure", m.abs_pressure), v("diff_pressure", m.diff_pressure);
  v("pressure_alt", m.pressure_alt), v("temperature", m.temperature);
  v("fields_updated", m.fields_updated), v("id", m.imu);
}
template <typename V> void visit(Timesync& m, V&& v) {
  v("tc1", m.tc1), v("ts1", m.ts1), v("target_system", m.target_system);
  v("target_component", m.target_component);
}
template <typename V> void visit(SetAttitudeTarget& m, V&& v) {
  v("time_boot_ms", m.time_boot_ms), v("q", m.q), v("body_roll_rate", m.body_roll_rate);
  v("body_pitch_rate", m.body_pitch_rate), v("body_yaw_rate", m.body_yaw_rate), v("thrust", m.thrust);
  v("target_system", m.target_system), v("target_component", m.target_component);
  v("type_mask", m.type_mask), v("thrust_body", m.thrust_body);
}
template <typename V> void visit(LandingTarget& m, V&& v) {
  v("time_usec", m.time_usec), v("angle_x", m.angle_x), v("angle_y", m.angle_y);
  v("distance", m.distance), v("size_x", m.size_x), v("size_y", m.size_y);
  v("target_num", m.target_num), v("frame", m.frame), v("x", m.x), v("y", m.y), v("z", m.z);
  v("q", m.q), v("type", m.type), v("position_valid", m.position_valid);
}
template <typename V> void visit(GimbalDeviceSetAttitude& m, V&& v) {
  v("q", m.q), v("angular_velocity_x", m.angular_velocity_x);
  v("angular_velocity_y", m.angular_velocity_y), v("angular_velocity_z", m.angular_velocity_z);
  v("flags", m.flags), v("target_system", m.target_system), v("target_component", m.target_component);
}
template <typename V> void visit(GimbalDeviceAttitudeStatus& m, V&& v) {
  v("time_boot_ms", m.time_boot_ms), v("q", m.q), v("angular_velocity_x", m.angular_velocity_x);
  v("angular_velocity_y", m.angular_velocity_y), v("angular_velocity_z", m.angular_velocity_z);
  v("failure_flags", m.failure_flags), v("flags", m.flags), v("target_system", m.target_system);
  v("target_component", m.target_component), v("delta_yaw", m.delta_yaw);
  v("delta_yaw_velocity", m.delta_yaw_velocity), v("gimbal_device_id", m.gimbal_device_id);
}

/// A JSON value as the field's type: 64-bit integers come as decimal
/// strings, NaN as "NaN".
template <typename T>
T value_of(const nlohmann::json& j) {
  if constexpr (std::is_floating_point_v<T>) {
    if (j.is_string()) return j == "NaN" ? std::numeric_limits<T>::quiet_NaN() : T(std::stod(j.get<std::string>()));
    return static_cast<T>(j.get<double>());
  } else if (j.is_string()) {
    return std::is_signed_v<T> ? static_cast<T>(std::stoll(j.get<std::string>()))
                               : static_cast<T>(std::stoull(j.get<std::string>()));
  } else {
    return j.get<T>();
  }
}

template <typename T>
void assign(T& field, const nlohmann::json& j) {
  if constexpr (std::is_arithmetic_v<T>) {
    field = value_of<T>(j);
  } else {
    ASSERT_EQ(j.size(), field.size());
    for (size_t i = 0; i < field.size(); ++i) field[i] = value_of<typename T::value_type>(j[i]);
  }
}

template <typename T>
void expect_same(const T& field, const nlohmann::json& j, const std::string& where) {
  if constexpr (std::is_floating_point_v<T>) {
    const T want = value_of<T>(j);
    if (std::isnan(want))
      EXPECT_TRUE(std::isnan(field)) << where;
    else
      EXPECT_EQ(field, want) << where;  // the same float: both round the same double
  } else if constexpr (std::is_arithmetic_v<T>) {
    EXPECT_EQ(field, value_of<T>(j)) << where;
  } else {
    ASSERT_EQ(j.size(), field.size()) << where;
    for (size_t i = 0; i < field.size(); ++i) expect_same(field[i], j[i], where + "[" + std::to_string(i) + "]");
  }
}

std::vector<uint8_t> from_hex(const std::string& hex) {
  std::vector<uint8_t> bytes;
  for (size_t i = 0; i + 1 < hex.size(); i += 2) bytes.push_back(static_cast<uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return bytes;
}

/// One golden frame of message M: read by alight's parser (and checked with
/// the key) to the same fields; made by alight's encoder and signer from
/// them, byte for byte.
template <typename M>
void check(const nlohmann::json& record) {
  const std::string where = record["message"].get<std::string>() + " seq " + std::to_string(record["seq"].get<int>());
  SCOPED_TRACE(where);
  const std::vector<uint8_t> bytes = from_hex(record["hex"]);
  const nlohmann::json& fields = record["fields"];
  const bool is_signed = record.contains("signature");
  const Registry known = common_messages();
  Parser parser(known, Framing::kDatagrams);
  parser.feed(bytes);
  const std::vector<Frame> frames = parse_all(parser);
  ASSERT_EQ(frames.size(), 1u) << record["hex"];
  const Frame& f = frames[0];
  EXPECT_EQ(f.id, record["id"].get<uint32_t>());
  EXPECT_EQ(f.seq, record["seq"].get<int>());
  EXPECT_EQ(f.system, record["system"].get<int>());
  EXPECT_EQ(f.component, record["component"].get<int>());
  ASSERT_EQ(f.signed_frame, is_signed);
  M decoded = M::unpack(f.payload);
  visit(decoded, [&](const char* name, const auto& field) {
    ASSERT_TRUE(fields.contains(name)) << name;
    expect_same(field, fields[name], where + " " + name);
  });

  M m;
  visit(m, [&](const char* name, auto& field) { assign(field, fields[name]); });
  std::array<uint8_t, kMaxFrame> out;
  size_t n = encode(m, static_cast<uint8_t>(record["seq"].get<int>()), static_cast<uint8_t>(record["system"].get<int>()),
                    static_cast<uint8_t>(record["component"].get<int>()), out);
  if (is_signed) {
    const nlohmann::json& s = record["signature"];
    // The key as ground stations make it of the passphrase, as node-mavlink made it.
    const SigningKey key = key_from_passphrase(s["passphrase"].get<std::string>());
    EXPECT_EQ(key, *parse_signing_key(s["key"].get<std::string>()));
    const int64_t unix_ns = s["unix_ms"].get<int64_t>() * 1'000'000;
    Verifier verifier(key);
    EXPECT_EQ(verifier.check(f, unix_ns), Verifier::Verdict::kGood);
    EXPECT_EQ(timestamp_of(f), s["timestamp"].get<uint64_t>());
    EXPECT_EQ(f.signature[0], s["link"].get<int>());
    Signer signer(key, static_cast<uint8_t>(s["link"].get<int>()));
    n = signer.sign(out, n, M::kDefinition, unix_ns);
  }
  EXPECT_EQ(std::vector<uint8_t>(out.begin(), out.begin() + static_cast<ptrdiff_t>(n)), bytes);
}

}  // namespace golden

TEST(MavlinkGolden, TheFileIsWhatNodeMavlinkWrites) {
  // The committed frames written again by the pinned node-mavlink: the same bytes.
  char out[] = "/tmp/alight-golden-XXXXXX";
  const int fd = mkstemp(out);
  ASSERT_GE(fd, 0);
  close(fd);
  const std::string js = MAVLINK_JS_DIR;
  ASSERT_EQ(std::system((std::string(MAVLINK_NODE) + " " + js + "/golden_frames.js " + out + " >/dev/null").c_str()), 0);
  const auto text = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(text(out), text(std::string(ALIGHT_SOURCE_DIR) + "/tests/mavlink/golden_frames.txt"));
  unlink(out);
}

TEST(MavlinkGolden, NodeMavlinksFramesReadAndMadeAlike) {
  std::ifstream in(std::string(ALIGHT_SOURCE_DIR) + "/tests/mavlink/golden_frames.txt");
  ASSERT_TRUE(in) << "tests/mavlink/golden_frames.txt";
  const std::map<std::string, void (*)(const nlohmann::json&)> checks = {
      {"HEARTBEAT", &golden::check<Heartbeat>},
      {"ATTITUDE", &golden::check<Attitude>},
      {"LOCAL_POSITION_NED", &golden::check<LocalPositionNed>},
      {"HIGHRES_IMU", &golden::check<HighresImu>},
      {"TIMESYNC", &golden::check<Timesync>},
      {"SET_ATTITUDE_TARGET", &golden::check<SetAttitudeTarget>},
      {"LANDING_TARGET", &golden::check<LandingTarget>},
      {"GIMBAL_DEVICE_SET_ATTITUDE", &golden::check<GimbalDeviceSetAttitude>},
      {"GIMBAL_DEVICE_ATTITUDE_STATUS", &golden::check<GimbalDeviceAttitudeStatus>}};
  std::set<std::string> seen;
  int frames = 0, signed_frames = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const nlohmann::json record = nlohmann::json::parse(line);
    const auto check = checks.find(record["message"]);
    ASSERT_NE(check, checks.end()) << record["message"];
    check->second(record);
    seen.insert(record["message"]);
    ++frames;
    signed_frames += record.contains("signature");
  }
  EXPECT_EQ(seen.size(), checks.size());  // every message alight speaks
  EXPECT_GE(frames, 20);
  EXPECT_EQ(signed_frames * 2, frames);
}

}  // namespace
}  // namespace mavlink
