// Simulator speed (run pinned to one core: taskset -c 0): one physics step (flight controller +
// RK4), one second of simulated flight without rendering (400 steps and every sensor stream), and
// the dataset writer's PNG encoding of one 640x480 camera frame — the part that bounds
// `--record-dataset` at `--speed max`.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>

#include "io/png.h"
#include "sim/simulator.h"

namespace vireo::sim {
namespace {

void PhysicsStep(benchmark::State& st) {
  const VehicleParams vp;
  const FlightControllerParams fc;
  VehicleState s = hover_state(vp, Vec3(0, 0, -20), 0);
  FlightCommand c;
  c.roll_rad = 0.2;
  for (auto _ : st) {
    s = rk4_step(vp, s, flight_controller(vp, fc, s, c), Vec3(1, 0, 0), 0.0025);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(PhysicsStep);

void OneSimulatedSecondWithoutRendering(benchmark::State& st) {
  Scenario sc = default_scenario();
  sc.pilot = PilotMode::manual;
  SimulatorOptions o;
  o.render = false;
  o.duration_s = 1.0;
  for (auto _ : st) {
    Simulator sim(sc, o);
    int n = 0;
    while (sim.next()) ++n;
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(OneSimulatedSecondWithoutRendering)->Unit(benchmark::kMillisecond);

void PngEncodeCameraFrame(benchmark::State& st) {
  // Smooth texture plus 2 grey levels of noise, like a rendered frame.
  cv::Mat texture(480, 640, CV_32FC3), noise(480, 640, CV_32FC3), img;
  cv::randn(texture, cv::Scalar::all(128), cv::Scalar::all(60));
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 4);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(2));
  cv::Mat(texture + noise).convertTo(img, CV_8UC3);
  const auto file = std::filesystem::temp_directory_path() / "vireo-sim-bench.png";
  io::PngOptions o;
  o.compression = static_cast<int>(st.range(0));
  o.rle = st.range(1) != 0;
  for (auto _ : st) benchmark::DoNotOptimize(io::write_png(file, img, o));
  std::filesystem::remove(file);
}
BENCHMARK(PngEncodeCameraFrame)->Args({1, 1})->Args({3, 0})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vireo::sim

BENCHMARK_MAIN();
