// The record codecs (alight/record.hpp): every landing message and the framework's
// header survive a round trip bit for bit, through the codecs the landing_taps plugin
// exports; bytes cut short, forged counts and impossible bools are refused.

#include "landing_record.hpp"

#include <alight/record.hpp>
#include <alight/tap.hpp>

#include <gtest/gtest.h>

#include <dlfcn.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <tuple>

namespace {

/// Sets every field to a random value: numbers over their whole range (NaN and
/// infinities included for floating point), vectors to a random length.
struct Filler {
  std::mt19937_64& rng;
  template <class F>
  void number(F& f) {
    if constexpr (std::is_same_v<F, bool>) {
      f = rng() & 1;
    } else if constexpr (std::is_floating_point_v<F>) {
      const uint64_t pick = rng() % 8;
      f = pick == 0 ? std::numeric_limits<F>::quiet_NaN()
          : pick == 1
              ? -std::numeric_limits<F>::infinity()
              : static_cast<F>(std::ldexp(double(rng() % 1000000) - 5e5, int(rng() % 40) - 20));
    } else if constexpr (std::is_enum_v<F>) {
      f = static_cast<F>(rng() % 8);
    } else {
      f = static_cast<F>(rng());
    }
  }
  template <class F>
  void operator()(F& f, const char*) {
    if constexpr (std::is_arithmetic_v<F> || std::is_enum_v<F>) {
      number(f);
    } else if constexpr (std::is_array_v<F>) {
      for (auto& x : f) number(x);
    } else if constexpr (alight::record::FixedMatrix<F>) {
      for (int i = 0; i < f.size(); ++i) number(f.data()[i]);
    } else {
      f.resize(rng() % 5000);
      for (auto& x : f) number(x);
    }
  }
};

template <class T>
T random_message(std::mt19937_64& rng) {
  T m{};
  Filler fill{rng};
  alight::record::header_fields(fill, m.header);
  record_fields(fill, m);
  return m;
}

std::string encoded(const alight_record_codec& c, const void* m) {
  std::string bytes(16, '\0');
  size_t n = c.encode(m, reinterpret_cast<unsigned char*>(bytes.data()), bytes.size());
  if (n > bytes.size()) {
    bytes.resize(n);
    n = c.encode(m, reinterpret_cast<unsigned char*>(bytes.data()), bytes.size());
  }
  bytes.resize(n);
  return bytes;
}

class LandingCodecs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    handle_ = dlopen(ALIGHT_PLUGIN_DIR "/landing_taps.so", RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(handle_, nullptr) << dlerror();
    auto records = reinterpret_cast<const alight_record_codec_table* (*)()>(
        dlsym(handle_, ALIGHT_RECORD_CODECS_SYMBOL));
    auto taps = reinterpret_cast<const alight_tap_codec_table* (*)()>(
        dlsym(handle_, ALIGHT_TAP_CODECS_SYMBOL));
    ASSERT_TRUE(records && taps);
    records_ = records();
    taps_ = taps();
  }
  static const alight_record_codec* find(std::string_view type) {
    for (size_t i = 0; i < records_->count; ++i)
      if (type == records_->codecs[i].message_type) return &records_->codecs[i];
    return nullptr;
  }

  template <class T>
  void round_trip(std::mt19937_64& rng) {
    const alight_record_codec* c = find(T::kType);
    ASSERT_NE(c, nullptr) << T::kType;
    EXPECT_EQ(c->message_size, sizeof(T));
    EXPECT_STREQ(c->layout, alight::record::layout<T>())
        << "the plugin and this test were built from other headers";
    for (int trial = 0; trial < 20; ++trial) {
      const T original = random_message<T>(rng);
      const std::string bytes = encoded(*c, &original);
      ASSERT_GT(bytes.size(), 0u);
      T back{};
      ASSERT_TRUE(
          c->decode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), &back))
          << T::kType;
      EXPECT_EQ(encoded(*c, &back), bytes)
          << T::kType << ": decoding and encoding again changed a bit";
      EXPECT_EQ(back.header.stamp.ns, original.header.stamp.ns);
      EXPECT_EQ(back.header.seq, original.header.seq);
      for (int i = 0; i < alight::kMaxOrigins; ++i) {
        EXPECT_EQ(back.header.origins[i].source, original.header.origins[i].source);
        EXPECT_EQ(back.header.origins[i].stamp_ns, original.header.origins[i].stamp_ns);
      }
      // One more byte, or one less, is not a message.
      std::string longer = bytes + '\0';
      EXPECT_FALSE(
          c->decode(reinterpret_cast<const unsigned char*>(longer.data()), longer.size(), &back));
      EXPECT_FALSE(
          c->decode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size() - 1, &back));
    }
  }

  static void* handle_;
  static const alight_record_codec_table* records_;
  static const alight_tap_codec_table* taps_;
};

void* LandingCodecs::handle_ = nullptr;
const alight_record_codec_table* LandingCodecs::records_ = nullptr;
const alight_tap_codec_table* LandingCodecs::taps_ = nullptr;

TEST_F(LandingCodecs, EveryMessageTypeWithATapCodecHasARecordCodec) {
  std::set<std::string> recorded;
  for (size_t i = 0; i < records_->count; ++i) recorded.insert(records_->codecs[i].message_type);
  for (size_t i = 0; i < taps_->count; ++i)
    EXPECT_TRUE(recorded.count(taps_->codecs[i].message_type)) << taps_->codecs[i].message_type;
  EXPECT_EQ(records_->count, 11u) << "every type of landing/messages.hpp";
}

TEST_F(LandingCodecs, EveryMessageRoundTripsBitForBit) {
  std::mt19937_64 rng(19);
  std::apply([&](auto... type) { (round_trip<decltype(type)>(rng), ...); },
             std::tuple<landing::Image, landing::ImuSample, landing::VehicleTruth,
                        landing::PtuState, landing::PtuCommand, landing::ExposureCommand,
                        landing::ControlCommand, landing::PadDetection, landing::VisionPose,
                        landing::NavState, landing::LandingStatus>{});
}

TEST_F(LandingCodecs, EveryPrefixOfAMessageIsRefused) {
  std::mt19937_64 rng(3);
  const alight_record_codec* c = find(landing::ImuSample::kType);
  const landing::ImuSample m = random_message<landing::ImuSample>(rng);
  const std::string bytes = encoded(*c, &m);
  landing::ImuSample back;
  for (size_t n = 0; n < bytes.size(); ++n)
    EXPECT_FALSE(c->decode(reinterpret_cast<const unsigned char*>(bytes.data()), n, &back))
        << n << " bytes";
}

TEST_F(LandingCodecs, AForgedPixelCountIsRefusedBeforeAnyAllocation) {
  landing::Image image;
  image.width = image.height = 2;
  image.pixels.assign(4, 7);
  const alight_record_codec* c = find(landing::Image::kType);
  std::string bytes = encoded(*c, &image);
  const size_t count_at = 64 + 4 + 4;  // header, width, height
  const uint64_t forged = uint64_t{1} << 60;
  bytes.replace(count_at, sizeof forged, reinterpret_cast<const char*>(&forged), sizeof forged);
  landing::Image back;
  EXPECT_FALSE(
      c->decode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), &back));
  EXPECT_LT(back.pixels.capacity(), 1u << 20);
}

TEST_F(LandingCodecs, ABoolByteOtherThanZeroOrOneIsRefused) {
  landing::ImuSample m;
  const alight_record_codec* c = find(landing::ImuSample::kType);
  std::string bytes = encoded(*c, &m);
  bytes[64] = 2;  // has_gyro
  EXPECT_FALSE(c->decode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), &m));
}

TEST_F(LandingCodecs, TheLayoutNamesEveryFieldWithItsType) {
  EXPECT_STREQ(find(landing::PtuState::kType)->layout,
               "header.v1; f64 pan_rad; f64 tilt_rad; f64 pan_rate_rad_s; f64 tilt_rate_rad_s");
  EXPECT_STREQ(
      find(landing::Image::kType)->layout,
      "header.v1; i32 width; i32 height; vec<u8> pixels; f64 shutter_s; f64 gain; u64 frame");
  EXPECT_NE(std::string(find(landing::LandingStatus::kType)->layout).find("enum<i32> mode"),
            std::string::npos);
}

}  // namespace
