// Stereo height and motion speed on real simulator frames (stereo-survey, 320x240), one frame
// pair per iteration; run pinned to one core: taskset -c 0 build/.../vireo-bench-stereo.
// Bar (issue 5): height + motion <= 3 ms per frame pair. The paper ran at 10 fps (100 ms).
// height_and_motion/real_cameras: the same stretch of stereo-survey-real (issue 19: noisy pairs,
// measured and smoothed; bar: within 20 % of the clean pairs' cost before issue 19).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>

#include <vector>

#include "io/sources.h"
#include "sim/simulator.h"
#include "sim/source.h"
#include "stereo/odometry.h"
#include "stereo/survey.h"

namespace vireo::stereo {
namespace {

struct Pair {
  cv::Mat left, right;
  std::int64_t stamp_ns;
};

struct Flight {
  std::vector<Pair> pairs;
  std::optional<StereoRig> rig;
};

/// 100 consecutive pairs from 12 s into `scenario` (the survey: 3 to 9 m, turning and climbing).
Flight record_flight(const char* scenario) {
  Flight out;
  auto s = sim::load_scenario(scenario, VIREO_SCENARIO_DIR);
  if (!s.ok()) return out;
  sim::SimulatorOptions o;
  o.duration_s = 12 + 100 / 15.0;
  sim::Simulator sim(test::stereo_only(*s), o);
  const auto& cams = sim.cameras();
  int li = -1, ri = -1;
  for (std::size_t i = 0; i < cams.size(); ++i) {
    if (cams[i].name == "cam_left") li = static_cast<int>(i);
    if (cams[i].name == "cam_right") ri = static_cast<int>(i);
  }
  auto rig = make_rig(sim::camera_info(cams[li], s->pantilt, {}),
                      sim::camera_info(cams[ri], s->pantilt, {}));
  if (!rig.ok()) return out;
  out.rig = *rig;
  cv::Mat left;
  while (auto e = sim.next()) {
    auto* fr = std::get_if<sim::CameraFrame>(&*e);
    if (!fr || fr->stamp_ns < 12'000'000'000) continue;
    if (fr->camera_index == li) left = fr->image;
    if (fr->camera_index == ri && !left.empty())
      out.pairs.push_back({left, fr->image, fr->stamp_ns});
  }
  return out;
}

const Flight& flight() {
  static const Flight f = record_flight("stereo-survey");
  return f;
}

/// The same pairs under real camera conditions (issue 19): noisy, so they are smoothed.
const Flight& real_flight() {
  static const Flight f = record_flight("stereo-survey-real");
  return f;
}

/// Thread CPU time per pair; the smallest is reported as `min_cpu_ms`.
class FrameTimer {
 public:
  void start() { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0_); }
  void stop() {
    timespec t1;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
    const double ms = (t1.tv_sec - t0_.tv_sec) * 1e3 + (t1.tv_nsec - t0_.tv_nsec) * 1e-6;
    best_ms_ = std::min(best_ms_, ms);
  }
  void report(benchmark::State& st) const { st.counters["min_cpu_ms"] = best_ms_; }

 private:
  timespec t0_{};
  double best_ms_ = 1e9;
};

void height(benchmark::State& st) {
  const Flight& f = flight();
  if (f.pairs.empty()) return st.SkipWithError("no frames");
  StereoHeight h(*f.rig);
  std::size_t i = 0, valid = 0, n = 0;
  FrameTimer timer;
  for (auto _ : st) {
    const Pair& p = f.pairs[i++ % f.pairs.size()];
    timer.start();
    const HeightEstimate e = h.estimate(p.left, p.right);
    timer.stop();
    valid += e.valid;
    ++n;
  }
  timer.report(st);
  st.counters["valid_fraction"] = static_cast<double>(valid) / std::max<std::size_t>(1, n);
}

void height_and_motion(benchmark::State& st, const OdometryConfig& c, bool real = false) {
  const Flight& f = real ? real_flight() : flight();
  if (f.pairs.empty()) return st.SkipWithError("no frames");
  StereoOdometry odo(*f.rig, c);
  std::size_t i = 0, valid = 0, n = 0;
  FrameTimer timer;
  for (auto _ : st) {
    if (i % f.pairs.size() == 0) odo.reset();  // the sequence restarts: a new origin
    const Pair& p = f.pairs[i++ % f.pairs.size()];
    timer.start();
    const OdometryEstimate e = odo.update(p.left, p.right, p.stamp_ns);
    timer.stop();
    valid += e.valid;
    ++n;
  }
  timer.report(st);
  st.counters["valid_fraction"] = static_cast<double>(valid) / std::max<std::size_t>(1, n);
}

/// The stages of one image of the pair: grey conversion, then Harris corners and patches.
void stage_corners(benchmark::State& st) {
  const Flight& f = flight();
  if (f.pairs.empty()) return st.SkipWithError("no frames");
  cv::Mat grey, right;
  Features out;
  CornerScratch scratch;
  std::size_t i = 0;
  FrameTimer timer;
  for (auto _ : st) {
    const Pair& p = f.pairs[i++ % f.pairs.size()];
    timer.start();
    f.rig->rectify(p.left, p.right, grey, right);
    detect_features(grey, CornerConfig{}, out, scratch);
    timer.stop();
  }
  timer.report(st);
}

BENCHMARK(stage_corners)->Unit(benchmark::kMillisecond);
BENCHMARK(height)->Unit(benchmark::kMillisecond);
OdometryConfig without_icp() {
  OdometryConfig c;
  c.refine_icp = false;
  return c;
}

BENCHMARK_CAPTURE(height_and_motion, icp, OdometryConfig{})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(height_and_motion, correspondences_only, without_icp())
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(height_and_motion, sparse_corners, OdometryConfig::sparse_corners())
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(height_and_motion, real_cameras, OdometryConfig{}, true)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vireo::stereo

BENCHMARK_MAIN();
