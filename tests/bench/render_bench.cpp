// Rendering speed, one frame per iteration (run pinned to one core: taskset -c 0).
// Bars (issue 3): omni 640x480 <= 4 ms, stereo pair (2 x 320x240) <= 3 ms, tracking 640x480
// <= 3 ms, each with all sensor effects; the tracking frame has the van and the mark in view.
// The "fx" variants add the camera effects of the *-real scenarios (render/camera_effects.h):
// vignetting, shot noise, N motion-blur sub-frames (5 = the 2.4 px worst case of
// stereo-survey-real at 0.5 px spacing; 1 = without motion blur), JPEG 85 for omni and tracking.
#include "render/camera_effects.h"
#include "render/kernel.h"
#include "render/omni_renderer.h"
#include "render/pinhole_renderer.h"
#include "render/scenes.h"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <ctime>

namespace vireo::render {
namespace {

using geometry::rad;

const World& world() {
  static const World w(WorldConfig{});
  return w;
}

/// Thread CPU time of one frame; the smallest over a run is reported as the `min_cpu_ms` counter
/// (the frame cost without interference from other processes sharing the core's caches).
class FrameTimer {
 public:
  void start() { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0_); }
  void stop() {
    timespec t1;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
    best_ms_ =
        std::min(best_ms_, (t1.tv_sec - t0_.tv_sec) * 1e3 + (t1.tv_nsec - t0_.tv_nsec) * 1e-6);
  }
  void report(benchmark::State& st) const { st.counters["min_cpu_ms"] = best_ms_; }

 private:
  timespec t0_{};
  double best_ms_ = 1e9;
};

/// The camera effects of a benchmark variant; frames = 0: none (the plain sensor effects).
struct Fx {
  int frames = 0;
  int jpeg_quality = 0;
};

/// Sets the effects on `s` (at its world_T_camera): the sub-frame poses spread 1 cm along x.
void set_fx(RenderState& s, const Fx& fx, const cv::Mat& vignetting) {
  if (fx.frames == 0) return;
  s.vignetting = vignetting;
  s.noise_sigma = 5.5;
  s.shot_noise_gain = 0.2;
  s.jpeg_quality = fx.jpeg_quality;
  s.exposure_world_T_camera.clear();
  for (int k = 0; fx.frames > 1 && k < fx.frames; ++k) {
    geometry::Pose p = s.world_T_camera;
    p.translation().x() += 0.01 * ((k + 0.5) / fx.frames - 0.5);
    s.exposure_world_T_camera.push_back(p);
  }
}

/// A pose that changes every frame (so nothing is cached between iterations).
geometry::EulerZyx attitude(int i) {
  return {rad(20) * std::sin(0.1 * i), rad(12) * std::cos(0.13 * i), rad(3) * i};
}

void omni(benchmark::State& st, Kernel k, Fx fx = {}) {
  set_kernel(k);
  const OmniRenderer r(testing::omni_camera(), world(), testing::omni_rig());
  const cv::Mat vignetting =
      vignetting_map(testing::omni_camera(), {Vignetting::Model::polynomial, 1, -0.3, 0});
  RenderState s;
  cv::Mat out;
  int i = 0;
  FrameTimer timer;
  for (auto _ : st) {
    s.world_T_camera = testing::pose({0.5 * i, 0.2 * i, -40}, attitude(i));
    s.noise_seed = static_cast<std::uint64_t>(i++);
    set_fx(s, fx, vignetting);
    timer.start();
    r.render(s, out);
    timer.stop();
    benchmark::DoNotOptimize(out.data);
  }
  timer.report(st);
  set_kernel(Kernel::automatic);
}

void stereo_pair(benchmark::State& st, Kernel k, Fx fx = {}) {
  set_kernel(k);
  const PinholeRenderer r(testing::stereo_camera(), world());
  const cv::Mat vignetting =
      vignetting_map(testing::stereo_camera(), {Vignetting::Model::cos4, 0.5});
  RenderState s;
  cv::Mat left, right;
  int i = 0;
  FrameTimer timer;
  for (auto _ : st) {
    timer.start();
    const auto e = attitude(i);
    const geometry::Vec3 p(0.3 * i, 0.1 * i, -3.0 - std::sin(0.05 * i));
    s.world_T_camera = testing::pose(p, e, testing::body_R_down_camera(), {0, -0.05, 0.1});
    s.noise_seed = static_cast<std::uint64_t>(2 * i);
    set_fx(s, fx, vignetting);
    r.render(s, left);
    s.world_T_camera = testing::pose(p, e, testing::body_R_down_camera(), {0, 0.05, 0.1});
    s.noise_seed = static_cast<std::uint64_t>(2 * i + 1);
    set_fx(s, fx, vignetting);
    r.render(s, right);
    timer.stop();
    ++i;
    benchmark::DoNotOptimize(left.data);
    benchmark::DoNotOptimize(right.data);
  }
  timer.report(st);
  set_kernel(Kernel::automatic);
}

void tracking(benchmark::State& st, Kernel k, Fx fx = {}) {
  set_kernel(k);
  const PinholeRenderer r(testing::tracking_camera(), world());
  const cv::Mat vignetting =
      vignetting_map(testing::tracking_camera(), {Vignetting::Model::cos4, 0.5});
  RenderState s;
  cv::Mat out;
  int i = 0;
  FrameTimer timer;
  for (auto _ : st) {
    const geometry::EulerZyx e{0, 0, rad(0.5 * i)};
    s.world_T_camera = testing::pose({0.5 * i, 0, -25}, e, testing::body_R_forward_camera(rad(35)));
    const geometry::Mat3 R = geometry::rotation_from_euler(e);
    s.targets = {
        {Target::Kind::van, geometry::Vec3(0.5 * i, 0, 0) + R * geometry::Vec3(40, 0, 0), 0.3},
        {Target::Kind::ground_mark, geometry::Vec3(0.5 * i, 0, 0) + R * geometry::Vec3(35, -5, 0),
         0}};
    s.noise_seed = static_cast<std::uint64_t>(i++);
    set_fx(s, fx, vignetting);
    timer.start();
    r.render(s, out);
    timer.stop();
    benchmark::DoNotOptimize(out.data);
  }
  timer.report(st);
  set_kernel(Kernel::automatic);
}

/// The per-frame cost of the effects alone on a 640x480 frame.
void effect_alone(benchmark::State& st, int which) {
  cv::Mat img(480, 640, CV_8UC3), out;
  cv::randu(img, 0, 255);
  int i = 0;
  for (auto _ : st) {
    if (which == 0) jpeg_round_trip(img, out, 85);
    if (which == 1) add_shot_and_read_noise(img, static_cast<std::uint64_t>(i++), 4, 0.2);
    benchmark::DoNotOptimize(out.data);
  }
}

// "best" is what the renderers pick on this CPU (AVX-512 where present); "avx2" is what a CPU
// without AVX-512 runs; "portable" (baseline ISA) is the in-process baseline for the ratio.
BENCHMARK_CAPTURE(omni, best, Kernel::automatic)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(stereo_pair, best, Kernel::automatic)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tracking, best, Kernel::automatic)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(omni, avx2, Kernel::avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(stereo_pair, avx2, Kernel::avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tracking, avx2, Kernel::avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(omni, portable, Kernel::portable)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(stereo_pair, portable, Kernel::portable)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tracking, portable, Kernel::portable)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(effect_alone, jpeg85_640x480, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(effect_alone, shot_noise_640x480, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(omni, fx_still, Kernel::automatic, Fx{1, 85})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(omni, fx_blur5, Kernel::automatic, Fx{5, 85})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(stereo_pair, fx_still, Kernel::automatic, Fx{1, 0})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(stereo_pair, fx_blur5, Kernel::automatic, Fx{5, 0})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tracking, fx_still, Kernel::automatic, Fx{1, 85})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tracking, fx_blur5, Kernel::automatic, Fx{5, 85})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vireo::render
