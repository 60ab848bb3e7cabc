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
constexpr int kStep = 5;  // frame k's ramp starts at 16 + kStep k: told apart despite the rounding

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
  ASSERT_TRUE(capture->play(error)) << error;
  auto publisher = camera::GstPublisher::open(
      {.pipeline = camera::rtp_raw_sender(port), .width = kWidth, .height = kHeight}, error);
  ASSERT_TRUE(publisher) << error;

  std::vector<int64_t> pushed_at;
  for (int k = 0; k < kFrames; ++k) {
    pushed_at.push_back(monotonic_ns());
    ASSERT_TRUE(publisher->push(frame(k), error)) << error;
    std::this_thread::sleep_for(20ms);
  }
  std::vector<double> latency_ms;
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
    if (f->clock_ns > 0)
      latency_ms.push_back((f->clock_ns - pushed_at[static_cast<size_t>(k)]) * 1e-6);
  }
  // Loopback loses nothing at this rate with the receiver's buffer.
  EXPECT_GE(matched, kFrames - 1);
  ASSERT_FALSE(latency_ms.empty());
  std::sort(latency_ms.begin(), latency_ms.end());
  std::printf("push to arrival, %zu frames: p50 %.2f ms, max %.2f ms\n", latency_ms.size(),
              latency_ms[latency_ms.size() / 2], latency_ms.back());
}

TEST(GstPublisher, AFrameOfAnotherSizeIsRefused) {
  std::string error;
  auto publisher =
      camera::GstPublisher::open({.pipeline = "fakesink", .width = 8, .height = 4}, error);
  ASSERT_TRUE(publisher) << error;
  EXPECT_TRUE(publisher->push(std::vector<uint8_t>(32, 7), error)) << error;
  EXPECT_FALSE(publisher->push(std::vector<uint8_t>(31, 7), error));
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
