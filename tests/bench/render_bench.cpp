// Rendering speed, one frame per iteration (run pinned to one core: taskset -c 0).
// Bars (issue 3): omni 640x480 <= 4 ms, stereo pair (2 x 320x240) <= 3 ms, tracking 640x480
// <= 3 ms, each with all sensor effects; the tracking frame has the van and the mark in view.
#include "render/kernel.h"
#include "render/omni_renderer.h"
#include "render/pinhole_renderer.h"
#include "render/scenes.h"

#include <benchmark/benchmark.h>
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

/// A pose that changes every frame (so nothing is cached between iterations).
geometry::EulerZyx attitude(int i) {
  return {rad(20) * std::sin(0.1 * i), rad(12) * std::cos(0.13 * i), rad(3) * i};
}

void omni(benchmark::State& st, Kernel k) {
  set_kernel(k);
  const OmniRenderer r(testing::omni_camera(), world(), testing::omni_rig());
  RenderState s;
  cv::Mat out;
  int i = 0;
  FrameTimer timer;
  for (auto _ : st) {
    s.world_T_camera = testing::pose({0.5 * i, 0.2 * i, -40}, attitude(i));
    s.noise_seed = static_cast<std::uint64_t>(i++);
    timer.start();
    r.render(s, out);
    timer.stop();
    benchmark::DoNotOptimize(out.data);
  }
  timer.report(st);
  set_kernel(Kernel::automatic);
}

void stereo_pair(benchmark::State& st, Kernel k) {
  set_kernel(k);
  const PinholeRenderer r(testing::stereo_camera(), world());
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
    r.render(s, left);
    s.world_T_camera = testing::pose(p, e, testing::body_R_down_camera(), {0, 0.05, 0.1});
    s.noise_seed = static_cast<std::uint64_t>(2 * i + 1);
    r.render(s, right);
    timer.stop();
    ++i;
    benchmark::DoNotOptimize(left.data);
    benchmark::DoNotOptimize(right.data);
  }
  timer.report(st);
  set_kernel(Kernel::automatic);
}

void tracking(benchmark::State& st, Kernel k) {
  set_kernel(k);
  const PinholeRenderer r(testing::tracking_camera(), world());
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
    timer.start();
    r.render(s, out);
    timer.stop();
    benchmark::DoNotOptimize(out.data);
  }
  timer.report(st);
  set_kernel(Kernel::automatic);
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

}  // namespace
}  // namespace vireo::render
