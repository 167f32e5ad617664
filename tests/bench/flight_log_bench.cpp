// The agent's black box (runtime::FlightLog, the agent's own logger) under the issue-17 load:
// 50 Hz vehicle state, every estimate (attitude and stereo 15 Hz, tracking 30 Hz with full rule
// strengths), health and recording status 10 Hz, and 10 fps 320-px JPEG thumbnails. A flight
// minute is fed at 10x real time, paced, so the logger keeps up as it must in flight.
//
// Counters:
// - cpu_pct_of_core: the process's CPU time (the feeding thread and the logger's thread, JSON,
//   zstd, the disk) per second of flight, as a share of one core (bar: <= 3 %);
// - call_p999_us, call_max_us: the time a loop's call into the logger takes (what a loop tick
//   pays: the bar is that it never waits for the disk);
// - dropped: messages the logger refused (a full queue): must be 0.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "protocol/thumbnail.h"
#include "runtime/flight_log.h"

namespace {

using namespace vireo;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

// A 320x240 thumbnail of a textured scene, as the agent's encoder makes them (quality 70).
std::vector<std::uint8_t> thumbnail_transfer(int frame) {
  cv::Mat grey(240, 320, CV_8UC1);
  cv::randu(grey, 0, 255);
  cv::GaussianBlur(grey, grey, {0, 0}, 2.0);
  cv::putText(grey, std::to_string(frame), {40, 120}, cv::FONT_HERSHEY_SIMPLEX, 2, 255, 3);
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", grey, jpeg, {cv::IMWRITE_JPEG_QUALITY, 70});
  protocol::ThumbnailInfo info;
  info.camera = "cam_omni";
  info.width = 320;
  info.height = 240;
  info.full_width = 640;
  info.full_height = 480;
  info.stamp_ns = frame * 100'000'000LL;
  return protocol::encode_thumbnail(info, jpeg);
}

void BM_FlightLogOneFlightMinute(benchmark::State& state) {
  const fs::path dir =
      fs::temp_directory_path() / ("vireo-bench-flightlog-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::vector<std::vector<std::uint8_t>> thumbnails;
  for (int i = 0; i < 10; ++i) thumbnails.push_back(thumbnail_transfer(i));
  constexpr double kFlightS = 60, kSpeed = 10;
  constexpr std::int64_t kStepNs = 10'000'000;  // the flight in 10-ms steps of source time

  double cpu_pct = 0, p999_us = 0, max_us = 0, dropped = 0, bytes = 0;
  int run = 0;
  for (auto _ : state) {
    auto log =
        runtime::FlightLog::open(dir / ("run" + std::to_string(run++) + ".mcap"),
                                 {"bench", "bench", "sim", "manual", 1, "00", "as streamed"});
    if (!log) {
      state.SkipWithError(log.error().c_str());
      return;
    }
    std::vector<double> call_us;
    call_us.reserve(20000);
    auto timed = [&](auto&& f) {
      const auto t0 = Clock::now();
      f();
      call_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    };
    protocol::VehicleState vs;
    vs.onboard.valid = vs.truth.valid = 1;
    protocol::TrackingState ts;
    ts.state = 1;
    ts.pan_rules.assign(49, 128);
    ts.tilt_rules.assign(49, 64);
    ts.heading_rules.assign(25, 32);
    protocol::AttitudeEstimate att;
    att.skyline.resize(64);
    protocol::StereoEstimate st;
    protocol::AgentHealth health;
    health.loops.resize(4);
    health.cameras.resize(4);
    health.controllers.resize(3);
    const double cpu0 = cpu_seconds();
    const auto wall0 = Clock::now();
    for (std::int64_t t = 0; t < static_cast<std::int64_t>(kFlightS * 1e9); t += kStepNs) {
      const std::int64_t step = t / kStepNs;  // 100 per second
      if (step % 2 == 0) {
        sensor::OnboardSample o;
        o.stamp_ns = t;
        vs.stamp_ns = t;
        vs.onboard.roll_rad = static_cast<float>(t) * 1e-10f;
        timed([&] { (*log)->source_event(o, vs); });
      }
      if (step % 7 == 0) {
        att.stamp_ns = st.stamp_ns = t;
        timed([&] { (*log)->message(att); });
        timed([&] { (*log)->message(st); });
      }
      if (step % 3 == 0) {
        ts.stamp_ns = t;
        ts.u_px = static_cast<float>(step % 640);
        timed([&] { (*log)->message(ts); });
      }
      if (step % 10 == 0) {
        timed([&] { (*log)->message(health); });
        timed([&] { (*log)->message((*log)->status()); });
        timed([&] { (*log)->thumbnail(thumbnails[static_cast<std::size_t>(step / 10 % 10)]); });
      }
      std::this_thread::sleep_until(
          wall0 + std::chrono::nanoseconds(static_cast<std::int64_t>((t + kStepNs) / kSpeed)));
    }
    (*log)->close("bench");
    const double cpu = cpu_seconds() - cpu0;
    cpu_pct = cpu / kFlightS * 100;
    std::sort(call_us.begin(), call_us.end());
    p999_us = call_us[call_us.size() * 999 / 1000];
    max_us = call_us.back();
    const auto s = (*log)->status();
    dropped = static_cast<double>(s.dropped);
    bytes = static_cast<double>(s.bytes);
  }
  fs::remove_all(dir);
  state.counters["cpu_pct_of_core"] = cpu_pct;
  state.counters["call_p999_us"] = p999_us;
  state.counters["call_max_us"] = max_us;
  state.counters["dropped"] = dropped;
  state.counters["MB_per_min"] = bytes / 1e6;
}
BENCHMARK(BM_FlightLogOneFlightMinute)->Unit(benchmark::kSecond)->Iterations(2)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
