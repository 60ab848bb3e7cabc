// GstPublisher: frames out of an appsrc pipeline, here through the RTP stream of
// the rehearsal (rtp_raw_sender → UDP on 127.0.0.1 → rtp_raw_receiver) into a
// GstCapture: every frame's pixels, how long the trip takes, and the errors.

#include <camera/gst_capture.hpp>
#include <camera/gst_publisher.hpp>

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

using namespace std::chrono_literals;

constexpr int kWidth = 384, kHeight = 288, kFrames = 40;
constexpr int kGreyTolerance = 2;  // the 4:2:0 round trip's rounding [grey levels]
// Frame k's ramp starts at 16 + kStep k: told apart despite the rounding.
constexpr int kStep = 5;
// 50 Hz; frame kLateFrame pushed kLateNs late; the receiver plays kLeadNs before the first.
constexpr int64_t kPeriodNs = 20'000'000, kLateNs = 30'000'000, kLeadNs = 200'000'000;
constexpr int kLateFrame = 20;

int free_udp_port() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof a;
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length);
  close(fd);
  return ntohs(a.sin_port);
}

int64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

/// Frame k: a diagonal ramp moved by k, so that each frame differs.
std::vector<uint8_t> frame(int k) {
  std::vector<uint8_t> pixels(static_cast<size_t>(kWidth) * kHeight);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      pixels[static_cast<size_t>(y) * kWidth + x] =
          static_cast<uint8_t>(16 + (x + y + kStep * k) % 220);
  return pixels;
}

TEST(GstPublisher, FramesCrossTheRtpStreamOnLoopbackWhole) {
  const int port = free_udp_port();
  std::string error;
  auto capture = camera::GstCapture::open(
      {.pipeline = camera::rtp_raw_receiver(port, kWidth, kHeight), .queue_frames = 64}, error);
  ASSERT_TRUE(capture) << error;
  auto publisher = camera::GstPublisher::open(
      {.pipeline = camera::rtp_raw_sender(port), .width = kWidth, .height = kHeight}, error);
  ASSERT_TRUE(publisher) << error;

  // Frame k is taken at t0 + k·20 ms and pushed then, but for one pushed 30 ms
  // late (its world's thread preempted), which arrives as late.
  // A live receiver plays once frames come: they are pushed from another thread.
  const int64_t t0 = monotonic_ns() + kLeadNs;
  const auto taken = [&](int k) { return t0 + k * kPeriodNs; };
  std::string push_error;
  std::thread pusher([&] {
    for (int k = 0; k < kFrames; ++k) {
      const int64_t push_at = taken(k) + (k == kLateFrame ? kLateNs : 0);
      while (monotonic_ns() < push_at) std::this_thread::sleep_for(1ms);
      if (!publisher->push(frame(k), taken(k), push_error)) return;
    }
  });
  const bool playing = capture->play(error);
  pusher.join();
  ASSERT_TRUE(playing) << error;
  ASSERT_TRUE(push_error.empty()) << push_error;
  std::vector<double> delay_ms(kFrames, NAN);
  int matched = 0;
  while (auto f = capture->queue().pop_wait(1s)) {
    ASSERT_EQ(f->width, kWidth);
    ASSERT_EQ(f->height, kHeight);
    // Which frame: the one whose ramp it carries (the stream has no frame numbers).
    const int k = static_cast<int>(std::lround((f->pixels[0] - 16) / double{kStep}));
    ASSERT_LT(k, kFrames);
    const std::vector<uint8_t> sent = frame(k);
    int worst = 0;
    for (size_t i = 0; i < sent.size(); ++i)
      worst = std::max(worst, std::abs(int{f->pixels[i]} - int{sent[i]}));
    EXPECT_LE(worst, kGreyTolerance) << "frame " << k;
    ++matched;
    ASSERT_GT(f->clock_ns, 0);
    delay_ms[static_cast<size_t>(k)] = (f->clock_ns - taken(k)) * 1e-6;
  }
  // Loopback loses nothing at this rate with the receiver's buffer.
  EXPECT_GE(matched, kFrames - 1);
  // Each frame is stamped at its arrival: the one pushed late arrives late by as much.
  std::vector<double> on_time;
  for (int k = 0; k < kFrames; ++k)
    if (k != kLateFrame && std::isfinite(delay_ms[k])) on_time.push_back(delay_ms[k]);
  ASSERT_FALSE(on_time.empty());
  std::sort(on_time.begin(), on_time.end());
  const double median = on_time[on_time.size() / 2];
  if (std::isfinite(delay_ms[kLateFrame]))
    EXPECT_GT(delay_ms[kLateFrame], median + 0.5 * kLateNs * 1e-6);
  std::printf("taken to stamped at the receiver, %zu frames: p50 %.2f ms, max %.2f ms\n",
              on_time.size(), median, on_time.back());
}

TEST(GstPublisher, AFrameOfAnotherSizeIsRefused) {
  std::string error;
  auto publisher =
      camera::GstPublisher::open({.pipeline = "fakesink", .width = 8, .height = 4}, error);
  ASSERT_TRUE(publisher) << error;
  EXPECT_TRUE(publisher->push(std::vector<uint8_t>(32, 7), 0, error)) << error;
  EXPECT_FALSE(publisher->push(std::vector<uint8_t>(31, 7), 1, error));
  EXPECT_NE(error.find("31 bytes"), std::string::npos) << error;
  EXPECT_EQ(publisher->pushed(), 1u);
}

TEST(GstPublisher, APipelineThatDoesNotParseIsNamed) {
  std::string error;
  EXPECT_FALSE(
      camera::GstPublisher::open({.pipeline = "nosuchelement", .width = 8, .height = 4}, error));
  EXPECT_NE(error.find("nosuchelement"), std::string::npos) << error;
  EXPECT_FALSE(
      camera::GstPublisher::open({.pipeline = "fakesink", .width = 0, .height = 4}, error));
  EXPECT_NE(error.find("0x4"), std::string::npos) << error;
}

}  // namespace
