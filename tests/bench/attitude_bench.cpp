// Attitude estimators, one 640x480 frame per iteration (run pinned: taskset -c 0).
// Bars (issue 4): skyline roll/pitch <= 1.5 ms per frame, compass <= 0.5 ms per frame, and the
// FFT match against the brute-force eq. 8 search in the same run (the ratio is printed).
// Input: real simulator frames of the `manual` scenario, rendered once at start-up.
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <unistd.h>

#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "attitude/compass.h"
#include "attitude/skyline.h"
#include "io/sources.h"
#include "sim/source.h"

namespace vireo::attitude {
namespace {

struct Frames {
  sensor::CameraInfo info;
  std::vector<cv::Mat> images;  ///< frames with roll, pitch and yaw moving
};

const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    auto s = sim::load_scenario("manual", VIREO_SCENARIO_DIR);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.error().c_str());
      std::exit(1);
    }
    for (auto& c : s->cameras) c.enabled = c.name == "cam_omni";
    sim::SimulatorOptions o;
    o.duration_s = 4;
    sim::SimulatorSource src(*s, o);
    out.info = src.cameras().at(0);
    int n = 0;
    while (auto e = src.next()) {
      if (const auto* fr = std::get_if<sensor::Frame>(&*e)) {
        if (n++ % 6 == 0) out.images.push_back(fr->image.clone());
      }
    }
    return out;
  }();
  return f;
}

void BM_Skyline(benchmark::State& st) {
  const Frames& f = frames();
  const SkylineAttitude sky(f.info.omni(), f.info.body_T_sensor, f.info.mask);
  std::size_t i = 0, valid = 0, n = 0;
  for (auto _ : st) {
    const SkylineEstimate e = sky.estimate(f.images[i++ % f.images.size()]);
    valid += e.valid;
    ++n;
    benchmark::DoNotOptimize(e.roll_rad);
  }
  st.counters["valid"] = static_cast<double>(valid) / static_cast<double>(n);
}

void BM_Compass(benchmark::State& st, bool level) {
  const Frames& f = frames();
  CompassConfig cfg;
  cfg.level = level;
  VisualCompass compass(f.info.omni(), f.info.body_T_sensor, f.info.mask, cfg);
  const geometry::EulerZyx rp{0.2, -0.1, 0};
  std::size_t i = 0;
  for (auto _ : st) {
    const CompassEstimate e = compass.update(f.images[i++ % f.images.size()], rp);
    benchmark::DoNotOptimize(e.yaw_rad);
  }
}

// The matching step alone (two prepared panoramas), FFT against eq. 8.
struct Pair {
  cv::Mat a, b;
};
const Pair& pair() {
  static const Pair p = [] {
    const Frames& f = frames();
    const PanoramaSampler s(f.info.omni(), f.info.body_T_sensor, f.info.mask);
    Pair out;
    cv::Mat ua, ub;
    s.sample(f.images[0], 0, 0, out.a, ua);
    s.sample(f.images[1], 0, 0, out.b, ub);
    prepare_panorama(out.a, ua, CompassConfig{}.highpass_sigma_cols);
    prepare_panorama(out.b, ub, CompassConfig{}.highpass_sigma_cols);
    return out;
  }();
  return p;
}

void BM_MatchFft(benchmark::State& st) {
  const Pair& p = pair();
  const cv::Mat key = panorama_spectrum(p.b);
  const double ek = cv::norm(p.b, cv::NORM_L2SQR), ea = cv::norm(p.a, cv::NORM_L2SQR);
  for (auto _ : st) {
    // Per frame the compass transforms the new panorama and reuses the keyframe's spectrum.
    const ShiftMatch m = match_spectra(panorama_spectrum(p.a), key, ea, ek);
    benchmark::DoNotOptimize(m.shift_cols);
  }
}

void BM_MatchBruteEq8(benchmark::State& st) {
  const Pair& p = pair();
  for (auto _ : st) {
    const ShiftMatch m = match_shift_brute(p.a, p.b);
    benchmark::DoNotOptimize(m.shift_cols);
  }
}

BENCHMARK(BM_Skyline)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Compass, levelled, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Compass, unlevelled, false)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MatchFft)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MatchBruteEq8)->Unit(benchmark::kMicrosecond);

class Reporter : public benchmark::ConsoleReporter {
 public:
  Reporter()
      : ConsoleReporter(
            static_cast<OutputOptions>(OO_Tabular | (::isatty(STDOUT_FILENO) ? OO_Color : 0))) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred || r.run_type != Run::RT_Iteration) continue;
      ms_[r.run_name.str()] =
          r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e3;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::optional<double> ms(const std::string& name) const {
    auto it = ms_.find(name);
    return it == ms_.end() ? std::nullopt : std::optional<double>(it->second);
  }

 private:
  std::map<std::string, double> ms_;
};

}  // namespace
}  // namespace vireo::attitude

int main(int argc, char** argv) {
  using vireo::attitude::Reporter;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Reporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  auto bar = [](const char* what, std::optional<double> ms, double limit) {
    if (ms)
      std::printf("bar: %-34s %7.3f ms CPU per frame (bar %.1f ms)  %s\n", what, *ms, limit,
                  *ms <= limit ? "met" : "MISSED");
  };
  bar("skyline roll/pitch", reporter.ms("BM_Skyline"), 1.5);
  bar("compass (levelled panorama)", reporter.ms("BM_Compass/levelled"), 0.5);
  const auto fft = reporter.ms("BM_MatchFft"), brute = reporter.ms("BM_MatchBruteEq8");
  if (fft && brute)
    std::printf("ratio: brute-force eq. 8 / FFT match = %.3f ms / %.3f ms = %.0fx\n", *brute, *fft,
                *brute / *fft);
  return 0;
}
