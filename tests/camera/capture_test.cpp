// The capture library alone: the frame queue's two policies, the clock offset
// from bracketed reads, V4L2 control values, and GstCapture on videotestsrc
// pipelines (frames, sizes, numbers, times) and on pipelines that cannot start.

#include <camera/clock_offset.hpp>
#include <camera/exposure_writer.hpp>
#include <camera/frame_queue.hpp>
#include <camera/gst_capture.hpp>
#include <camera/v4l2_controls.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

namespace {

using namespace std::chrono_literals;
using camera::CapturedFrame;
using camera::FrameQueue;

CapturedFrame numbered(uint64_t index) {
  CapturedFrame f;
  f.index = index;
  return f;
}

TEST(FrameQueue, DropsTheOldestWhenFullAndCountsThem) {
  FrameQueue queue(3, FrameQueue::WhenFull::kDropOldest);
  for (uint64_t i = 0; i < 5; ++i) EXPECT_TRUE(queue.push(numbered(i)));
  EXPECT_EQ(queue.dropped(), 2u);
  EXPECT_EQ(queue.size(), 3u);
  for (uint64_t expected : {2u, 3u, 4u}) EXPECT_EQ(queue.pop()->index, expected);
  EXPECT_FALSE(queue.pop());
}

TEST(FrameQueue, WaitingProducerLosesNothingAndCloseReleasesIt) {
  FrameQueue queue(2, FrameQueue::WhenFull::kWait);
  std::thread producer([&] {
    for (uint64_t i = 0; i < 12; ++i) ASSERT_TRUE(queue.push(numbered(i)));
    EXPECT_FALSE(queue.push(numbered(99)));  // waits while full, until closed
  });
  for (uint64_t i = 0; i < 10; ++i) {
    std::optional<CapturedFrame> f = queue.pop_wait(5s);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->index, i);
  }
  while (queue.size() < 2) std::this_thread::sleep_for(1ms);  // 10 and 11; 99 waits for room
  std::this_thread::sleep_for(20ms);
  EXPECT_EQ(queue.size(), 2u);
  queue.close();
  producer.join();
  EXPECT_EQ(queue.pop()->index, 10u);
  EXPECT_EQ(queue.pop()->index, 11u);
  EXPECT_FALSE(queue.pop());
  EXPECT_EQ(queue.dropped(), 0u);
}

TEST(FrameQueue, PopWaitReturnsEmptyAfterItsTimeout) {
  FrameQueue queue(1, FrameQueue::WhenFull::kDropOldest);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(queue.pop_wait(30ms));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 30ms);
}

TEST(ClockOffset, KeepsTheNarrowestBracketAndBoundsItsError) {
  // The other clock runs 1 s behind; reads of the reference take 10 ns, but
  // the third sample was preempted for 1 ms between its reads.
  int64_t now = 5'000'000'000;
  int sample = 0, reads = 0;
  const auto reference = [&] {
    now += (reads++ % 2 == 1 && sample++ == 2) ? 1'000'000 : 10;
    return now;
  };
  const auto other = [&] { return now + 3 - 1'000'000'000; };  // read 3 ns after the first read
  const camera::ClockOffset o = camera::measure_clock_offset(reference, other, 8);
  EXPECT_EQ(o.uncertainty_ns, 5);
  EXPECT_LE(std::abs(o.offset_ns - 1'000'000'000), o.uncertainty_ns);
  EXPECT_EQ(o.samples, 8);
}

TEST(ClockOffset, OfTheSameClockIsZeroWithinItsBound) {
  const auto mono = [] {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
  };
  const camera::ClockOffset o = camera::measure_clock_offset(mono, mono, 32);
  EXPECT_LE(std::abs(o.offset_ns), o.uncertainty_ns + 1);
  EXPECT_LT(o.uncertainty_ns, 100'000);
}

TEST(ControlValue, RoundsToTheStepAndClampsToTheRange) {
  const camera::ControlRange exposure{
      .minimum = 3, .maximum = 2047, .step = 1, .default_value = 166};
  EXPECT_EQ(camera::control_value(0.004, 1e4, exposure), 40);   // 4 ms in 100 µs
  EXPECT_EQ(camera::control_value(0.00004, 1e4, exposure), 3);  // below the minimum
  EXPECT_EQ(camera::control_value(1.0, 1e4, exposure), 2047);
  EXPECT_EQ(camera::control_value(std::nan(""), 1e4, exposure), 3);
  const camera::ControlRange gain{.minimum = 16, .maximum = 248, .step = 8, .default_value = 32};
  EXPECT_EQ(camera::control_value(1.5, 32, gain), 48);
  EXPECT_EQ(camera::control_value(1.6, 32, gain), 48);  // 51.2 → the grid 16 + 8k
  EXPECT_EQ(camera::control_value(1.7, 32, gain), 56);  // 54.4
  EXPECT_EQ(camera::control_value(100, 32, gain), 248);
}

TEST(ExposureWriter, ASlowDeviceNeverHoldsUpTheCallerAndTheNewestCommandWins) {
  std::mutex mutex;
  std::vector<double> written;
  std::atomic<int> started{0};
  const auto slow = [&](double value, std::string&) -> std::optional<double> {
    ++started;
    std::this_thread::sleep_for(150ms);  // a control transfer that takes its time
    std::lock_guard lock(mutex);
    written.push_back(value);
    return value;
  };
  camera::ExposureWriter writer(slow,
                                [](double gain, std::string&) { return std::optional(gain); });
  writer.post(0.001, 1.0);
  while (started == 0) std::this_thread::sleep_for(1ms);  // the first write is under way
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 2; i <= 5; ++i) writer.post(0.001 * i, i);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 50ms);  // not the 150 ms the device takes
  writer.flush();
  EXPECT_EQ(written,
            (std::vector<double>{0.001, 0.005}));  // 2, 3 and 4 were replaced before their turn
  const camera::ExposureWriter::Applied applied = writer.applied();
  EXPECT_EQ(applied.shutter_s, 0.005);
  EXPECT_EQ(applied.gain, 5.0);
  EXPECT_EQ(applied.commands, 2u);
  EXPECT_TRUE(writer.take_warnings().empty());
}

TEST(ExposureWriter, AControlTheDeviceLacksIsToldOnceAndTheOtherStillSet) {
  camera::ExposureWriter writer([](double value, std::string&) { return std::optional(value); },
                                [](double, std::string& error) -> std::optional<double> {
                                  error = "/dev/video0 has no control gain (V4L2_CID_GAIN)";
                                  return std::nullopt;
                                });
  for (int i = 1; i <= 3; ++i) {
    writer.post(0.002 * i, 2.0);
    writer.flush();
  }
  EXPECT_EQ(writer.take_warnings(),
            (std::vector<std::string>{
                "gain commands ignored: /dev/video0 has no control gain (V4L2_CID_GAIN)"}));
  EXPECT_TRUE(writer.take_warnings().empty());
  EXPECT_EQ(writer.applied().shutter_s, 0.006);
  EXPECT_FALSE(writer.applied().gain);
  EXPECT_EQ(writer.applied().commands, 3u);
}

TEST(V4l2Controls, ADeviceThatIsNotV4l2OrAbsentIsNamed) {
  std::string error;
  EXPECT_FALSE(camera::V4l2Controls::open("/dev/null", error));
  EXPECT_NE(error.find("/dev/null: not a V4L2 device"), std::string::npos) << error;
  EXPECT_FALSE(camera::V4l2Controls::open("/dev/video99", error));
  EXPECT_EQ(error, "/dev/video99: No such file or directory");
}

std::unique_ptr<camera::GstCapture> open_playing(const camera::CaptureOptions& options) {
  std::string error;
  auto capture = camera::GstCapture::open(options, error);
  EXPECT_TRUE(capture) << error;
  if (!capture) return nullptr;
  EXPECT_TRUE(capture->play(error)) << error;
  return capture;
}

TEST(GstCapture, VideotestsrcFramesArriveGreyAtTheirSizeNumberedAndTimed) {
  auto capture =
      open_playing({.pipeline = "videotestsrc pattern=ball num-buffers=12 ! "
                                "video/x-raw,width=320,height=200,framerate=50/1 ! "
                                "videoconvert ! video/x-raw,format=GRAY8 ! appsink name=sink",
                    .queue_frames = 16});
  ASSERT_TRUE(capture);
  EXPECT_FALSE(capture->sink_appended());
  EXPECT_FALSE(capture->live());
  for (uint64_t i = 0; i < 12; ++i) {
    std::optional<CapturedFrame> f = capture->queue().pop_wait(5s);
    ASSERT_TRUE(f) << i;
    EXPECT_TRUE(f->grey);
    EXPECT_STREQ(f->format, "GRAY8");
    EXPECT_EQ(f->width, 320);
    EXPECT_EQ(f->height, 200);
    EXPECT_EQ(f->pixels.size(), 320u * 200u);
    EXPECT_EQ(f->index, i);
    EXPECT_EQ(f->offset, i);                        // videotestsrc numbers its buffers
    EXPECT_EQ(f->pts_ns, int64_t(i) * 20'000'000);  // 50 Hz
    EXPECT_EQ(f->duration_ns, 20'000'000);
    EXPECT_GT(f->clock_ns, 0);
  }
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!capture->ended() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(5ms);
  EXPECT_TRUE(capture->ended());
  EXPECT_EQ(capture->queue().dropped(), 0u);
}

TEST(GstCapture, APipelineWithoutAppsinkGetsTheGreySinkAppended) {
  auto capture =
      open_playing({.pipeline = "videotestsrc num-buffers=2 ! video/x-raw,width=64,height=48"});
  ASSERT_TRUE(capture);
  EXPECT_TRUE(capture->sink_appended());
  EXPECT_EQ(capture->description(),
            std::string("videotestsrc num-buffers=2 ! video/x-raw,width=64,height=48") +
                camera::GstCapture::kSinkSuffix);
  EXPECT_EQ(capture->negotiated_size(), std::pair(64, 48));
  std::optional<CapturedFrame> f = capture->queue().pop_wait(5s);
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->grey);
  EXPECT_EQ(f->width, 64);
}

TEST(GstCapture, AnOddWidthKeepsItsRowsPacked) {
  // GRAY8 rows are padded to 4 bytes in GStreamer's buffers; the frame's are not.
  auto capture = open_playing(
      {.pipeline = "videotestsrc num-buffers=1 pattern=gradient ! video/x-raw,width=37,height=5"});
  ASSERT_TRUE(capture);
  std::optional<CapturedFrame> f = capture->queue().pop_wait(5s);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->pixels.size(), 37u * 5u);
  for (int y = 1; y < 5; ++y)  // the gradient runs down the rows: each row one level
    for (int x = 0; x < 37; ++x)
      EXPECT_EQ(f->pixels[y * 37 + x], f->pixels[y * 37]) << x << "," << y;
}

TEST(GstCapture, ColourAtTheAppsinkIsNotGrey) {
  auto capture = open_playing(
      {.pipeline = "videotestsrc num-buffers=1 ! video/x-raw,format=RGB,width=32,height=32 ! "
                   "appsink caps=video/x-raw"});
  ASSERT_TRUE(capture);
  std::optional<CapturedFrame> f = capture->queue().pop_wait(5s);
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->grey);
  EXPECT_STREQ(f->format, "RGB");
  EXPECT_TRUE(f->pixels.empty());
}

TEST(GstCapture, LockstepLosesNoFrameOfAFastSource) {
  auto capture = open_playing(
      {.pipeline = "videotestsrc num-buffers=30 ! video/x-raw,width=16,height=16,framerate=1000/1",
       .queue_frames = 2,
       .lockstep = true});
  ASSERT_TRUE(capture);
  std::this_thread::sleep_for(100ms);  // the pipeline is well ahead of the reader: it waits
  for (uint64_t i = 0; i < 30; ++i) {
    std::optional<CapturedFrame> f = capture->queue().pop_wait(5s);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->index, i);
  }
  EXPECT_EQ(capture->queue().dropped(), 0u);
}

TEST(GstCapture, PipelinesThatCannotStartSayWhyNamingThePipeline) {
  std::string error;
  EXPECT_FALSE(
      camera::GstCapture::open({.pipeline = "videotestsrc ! nosuchelement ! appsink"}, error));
  EXPECT_EQ(error,
            "pipeline 'videotestsrc ! nosuchelement ! appsink' does not parse: no element "
            "\"nosuchelement\"");
  EXPECT_FALSE(camera::GstCapture::open({.pipeline = "videotestsrc ! ! appsink"}, error));
  EXPECT_NE(error.find("pipeline 'videotestsrc ! ! appsink' does not parse: "), std::string::npos)
      << error;
  EXPECT_FALSE(
      camera::GstCapture::open({.pipeline = "v4l2src device=/dev/video99 ! appsink"}, error));
  EXPECT_NE(error.find("pipeline 'v4l2src device=/dev/video99 ! appsink' does not start: "),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("/dev/video99"), std::string::npos) << error;
  EXPECT_FALSE(camera::GstCapture::open(
      {.pipeline = "videotestsrc ! appsink name=a videotestsrc ! appsink name=b"}, error));
  EXPECT_NE(error.find("has 2 appsinks: name the one to read 'sink'"), std::string::npos) << error;
}

TEST(GstCapture, FilePipelineQuotesThePath) {
  EXPECT_EQ(camera::file_pipeline("/tmp/a \"b\".mkv"),
            "filesrc location=\"/tmp/a \\\"b\\\".mkv\" ! decodebin ! videoconvert ! "
            "video/x-raw,format=GRAY8 ! "
            "appsink name=sink");
}

}  // namespace
