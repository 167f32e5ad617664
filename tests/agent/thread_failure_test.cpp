// Issue 14: an exception that escapes one of the agent's threads ends as one line and a clean
// stop (or, for a loop, the next frame), never std::terminate.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "runtime/guarded.h"
#include "runtime/loop_worker.h"
#include "runtime/source_pump.h"

namespace vireo::runtime {
namespace {

TEST(RunGuarded, ReturnsWhatEscaped) {
  EXPECT_EQ(run_guarded([] {}), std::nullopt);
  EXPECT_EQ(run_guarded([] { throw std::runtime_error("boom"); }), "boom");
  EXPECT_EQ(run_guarded([] { throw 42; }), "unknown exception");
}

// Two truth samples, then next() throws (or, with `throw_at` past them, ends).
class ThrowingSource : public sensor::FrameSource {
 public:
  explicit ThrowingSource(int throw_at) : throw_at_(throw_at) {}
  const std::vector<sensor::CameraInfo>& cameras() const override { return cameras_; }
  std::optional<sensor::Event> next() override {
    if (n_ == throw_at_) throw std::runtime_error("dataset reader: out of memory");
    if (n_ == 2) return std::nullopt;
    sensor::TruthSample s;
    s.stamp_ns = 1000 * ++n_;
    return s;
  }
  std::string description() const override { return "throwing"; }

 private:
  std::vector<sensor::CameraInfo> cameras_;
  int throw_at_;
  int n_ = 0;
};

struct PumpRun {
  std::vector<std::string> log;
  int finished = -1;
  int events = 0;
  bool closed = false;
};

PumpRun pump(int throw_at, bool consumer_throws) {
  PumpRun r;
  std::mutex m;
  std::atomic<bool> done{false};
  PumpConfig config;
  config.realtime = false;
  SourcePump p(
      [throw_at]() -> base::Result<std::unique_ptr<sensor::FrameSource>, std::string> {
        return std::unique_ptr<sensor::FrameSource>(std::make_unique<ThrowingSource>(throw_at));
      },
      config,
      [&](const std::string& line) {
        std::lock_guard lock(m);
        r.log.push_back(line);
      },
      [&](int code) {
        r.finished = code;
        done = true;
      });
  p.on_event = [&](const sensor::Event&) {
    ++r.events;
    if (consumer_throws) throw std::out_of_range("vector::at");
  };
  p.on_close = [&] { r.closed = true; };
  p.start();
  for (int i = 0; i < 500 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  p.stop();
  return r;
}

TEST(SourcePump, AnExceptionFromTheSourceIsOneLineAndExitCodeOne) {
  const PumpRun r = pump(1, false);
  EXPECT_EQ(r.finished, 1);
  EXPECT_EQ(r.events, 1);
  EXPECT_TRUE(r.closed);  // the consumers were closed while the source still existed
  ASSERT_GE(r.log.size(), 2u);
  EXPECT_EQ(r.log[1], "vireo-agent: source thread: dataset reader: out of memory");
}

TEST(SourcePump, AnExceptionFromAConsumerIsOneLineAndExitCodeOne) {
  const PumpRun r = pump(-1, true);
  EXPECT_EQ(r.finished, 1);
  EXPECT_EQ(r.events, 1);
  EXPECT_TRUE(r.closed);
  ASSERT_GE(r.log.size(), 2u);
  EXPECT_EQ(r.log[1], "vireo-agent: source thread: vector::at");
}

TEST(SourcePump, WithoutExceptionsItEndsWithZero) {
  const PumpRun r = pump(-1, false);
  EXPECT_EQ(r.finished, 0);
  EXPECT_EQ(r.events, 2);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.log.back(), "source finished");
}

TEST(LoopWorker, AJobThatThrowsIsCountedAndTheNextFramesRun) {
  std::atomic<int> ran{0};
  LoopWorker w("attitude", 0.1, /*lockstep=*/true);
  EXPECT_EQ(w.failure(), "");
  w.submit([] { throw std::runtime_error("cv::Exception: bad size"); });
  w.submit([&] { ++ran; });
  w.submit([] { throw std::logic_error("second"); });
  w.submit([] { throw 7; });
  w.submit([&] { ++ran; });
  w.wait_idle();  // returns: a failed job does not leave the worker busy
  EXPECT_EQ(ran, 2);
  EXPECT_EQ(w.done(), 5u);
  EXPECT_EQ(w.failure(), "attitude loop: cv::Exception: bad size (and 2 more frames failed)");
}

TEST(LoopWorker, OneFailureIsReportedAlone) {
  LoopWorker w("stereo", 0.1, /*lockstep=*/true);
  w.submit([] { throw std::runtime_error("boom"); });
  w.wait_idle();
  EXPECT_EQ(w.failure(), "stereo loop: boom");
}

}  // namespace
}  // namespace vireo::runtime
