// vireo-bench-control: one control tick of the visual servoing loop, the three default fuzzy
// controllers (pan, tilt, heading) in parallel with the heading engaged, over a fixed random
// sequence of target positions (issue 7's bar: <= 5 us per tick on one core).
// Run pinned to one core: taskset -c 0 vireo-bench-control (./vireo bench does).
#include <benchmark/benchmark.h>

#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <vector>

#include "control/servoing.h"

namespace {

using namespace vireo;

std::unique_ptr<control::ControllerSet> defaults() {
  std::map<std::string, std::string> texts;
  for (auto name : control::kSlotNames) {
    std::ifstream in(std::string(VIREO_CONTROLLERS_DIR) + "/" + std::string(name) + ".json");
    std::ostringstream s;
    s << in.rdbuf();
    texts[std::string(name)] = s.str();
  }
  auto set = control::ControllerSet::create(texts);
  if (!set) std::abort();
  return std::move(*set);
}

void BM_ControlTick(benchmark::State& state) {
  auto set = defaults();
  control::ServoConfig cfg;
  cfg.heading_enabled = true;  // all three controllers evaluate every tick
  control::Servoing servo(*set, cfg, 127.5, 150);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 640), v(0, 480);
  std::vector<std::pair<double, double>> targets(1024);
  for (auto& t : targets) t = {u(rng), v(rng)};
  std::size_t k = 0;
  for (auto _ : state) {
    const control::ServoTick t = servo.tick(targets[k++ & 1023], 0.1);
    benchmark::DoNotOptimize(t);
  }
  state.counters["bar_us"] = 5;
}
BENCHMARK(BM_ControlTick);

}  // namespace

BENCHMARK_MAIN();
