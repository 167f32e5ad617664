// vireo-bench-fuzzy: one evaluation of each default controller (2 inputs, 49 rules), Vireo against
// fuzzylite on the same controller (exported to FLL) and the same inputs, and issue 6's bars:
//   Vireo <= 1 us per evaluation; >= 10x faster than fuzzylite at its default resolution (100),
//   while more exact (fuzzylite's difference from Vireo shrinks as its resolution grows).
// Run pinned to one core: taskset -c 0 vireo-bench-fuzzy (./vireo bench does).
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "fuzzy/controller.h"
#include "fuzzy/layout.h"
#include "fuzzy_io/formats.h"

namespace {

using namespace vireo;

struct Subject {
  std::optional<fuzzy::Controller> vireo;
  std::unique_ptr<fl::Engine> fuzzylite;
  std::vector<std::array<double, 2>> inputs;  // inside the ranges, a fixed random sequence
};

std::unique_ptr<fl::Engine> fuzzylite_engine(const fuzzy::Definition& d, int resolution) {
  fuzzy_io::FllOptions options;
  options.resolution = resolution;
  const auto fll = fuzzy_io::to_fll(d, options);
  if (!fll) std::abort();
  std::unique_ptr<fl::Engine> e(fl::FllImporter().fromString(fll->text));
  std::string status;
  if (!e->isReady(&status)) {
    std::fprintf(stderr, "fuzzylite: %s\n", status.c_str());
    std::abort();
  }
  return e;
}

Subject& subject(const std::string& name, int fuzzylite_resolution = 100) {
  static std::map<std::pair<std::string, int>, Subject> cache;
  auto [it, fresh] = cache.try_emplace({name, fuzzylite_resolution});
  Subject& s = it->second;
  if (!fresh) return s;
  const auto file = fuzzy_io::read_file(std::string(VIREO_CONTROLLERS_DIR) + "/" + name + ".json");
  if (!file) std::abort();
  auto c = fuzzy::Controller::compile(file->definition);
  if (!c) std::abort();
  s.vireo.emplace(std::move(*c));
  s.fuzzylite = fuzzylite_engine(file->definition, fuzzylite_resolution);
  std::mt19937_64 rng(42);
  const auto& e = s.vireo->input(0);
  const auto& de = s.vireo->input(1);
  for (int k = 0; k < 1024; ++k) {
    s.inputs.push_back({std::uniform_real_distribution<double>(e.min, e.max)(rng),
                        std::uniform_real_distribution<double>(de.min, de.max)(rng)});
  }
  return s;
}

void BM_Vireo(benchmark::State& state, const char* name) {
  Subject& s = subject(name);
  std::size_t k = 0;
  double out[1];
  for (auto _ : state) {
    s.vireo->evaluate(s.inputs[k++ & 1023], out);
    benchmark::DoNotOptimize(out[0]);
  }
}

void BM_Fuzzylite(benchmark::State& state, const char* name, int resolution) {
  Subject& s = subject(name, resolution);
  fl::InputVariable* e = s.fuzzylite->getInputVariable(0);
  fl::InputVariable* de = s.fuzzylite->getInputVariable(1);
  fl::OutputVariable* out = s.fuzzylite->getOutputVariable(0);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& in = s.inputs[k++ & 1023];
    e->setValue(in[0]);
    de->setValue(in[1]);
    s.fuzzylite->process();
    benchmark::DoNotOptimize(out->getValue());
  }
}

BENCHMARK_CAPTURE(BM_Vireo, pan, "pan")->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_Fuzzylite, pan_resolution_100, "pan", 100)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_Vireo, tilt, "tilt")->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_Fuzzylite, tilt_resolution_100, "tilt", 100)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_Vireo, heading, "heading")->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_Fuzzylite, heading_resolution_100, "heading", 100)
    ->Unit(benchmark::kNanosecond);
// For scale: the pan controller with gaussian output terms at the same peaks (integrated by
// adaptive quadrature instead of in closed form).
void BM_VireoSmoothOutput(benchmark::State& state) {
  static const fuzzy::Controller smooth = [] {
    fuzzy::Definition d = subject("pan").vireo->definition();
    fuzzy::OutputVariable& o = d.outputs[0];
    const auto peaks = fuzzy::layout_peaks(*o.layout, o.min, o.max);
    const auto names = fuzzy::default_term_names(7);
    o.layout.reset();
    for (std::size_t k = 0; k < peaks.size(); ++k) {
      const double gap = k + 1 < peaks.size() ? peaks[k + 1] - peaks[k] : peaks[k] - peaks[k - 1];
      o.terms.push_back({names[k], fuzzy::Shape::gaussian, {peaks[k], 0.5 * gap}});
    }
    return *fuzzy::Controller::compile(d);
  }();
  Subject& s = subject("pan");
  std::size_t k = 0;
  double out[1];
  for (auto _ : state) {
    smooth.evaluate(s.inputs[k++ & 1023], out);
    benchmark::DoNotOptimize(out[0]);
  }
}
BENCHMARK(BM_VireoSmoothOutput)->Unit(benchmark::kMicrosecond);

// For scale: what fuzzylite costs at the resolution the agreement tests use.
BENCHMARK_CAPTURE(BM_Fuzzylite, pan_resolution_10000, "pan", 10'000)->Unit(benchmark::kMicrosecond);

// Keeps the console output and remembers each benchmark's time, for the summary lines.
class Reporter : public benchmark::ConsoleReporter {
 public:
  Reporter()
      : ConsoleReporter(
            static_cast<OutputOptions>(OO_Tabular | (::isatty(STDOUT_FILENO) ? OO_Color : 0))) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type != Run::RT_Iteration && !median) continue;
      const std::string name = r.run_name.str();
      if (r.run_type == Run::RT_Iteration && medians_.count(name)) continue;
      if (median) medians_.insert(name);
      ns_[name] = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e9;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::optional<double> ns(const std::string& name) const {
    auto it = ns_.find(name);
    return it == ns_.end() ? std::nullopt : std::optional<double>(it->second);
  }

 private:
  std::map<std::string, double> ns_;
  std::set<std::string> medians_;
};

/// The largest |fuzzylite - Vireo| / output range over the benchmark's inputs.
double max_difference(const char* name, int resolution) {
  Subject& s = subject(name, resolution);
  const double range = s.vireo->output(0).max - s.vireo->output(0).min;
  double worst = 0;
  for (const auto& in : s.inputs) {
    double ours[1];
    s.vireo->evaluate(in, ours);
    s.fuzzylite->getInputVariable(0)->setValue(in[0]);
    s.fuzzylite->getInputVariable(1)->setValue(in[1]);
    s.fuzzylite->process();
    worst =
        std::max(worst, std::abs(s.fuzzylite->getOutputVariable(0)->getValue() - ours[0]) / range);
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Reporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  for (const char* name : {"pan", "tilt", "heading"}) {
    const auto ours = reporter.ns(std::string("BM_Vireo/") + name);
    const auto theirs = reporter.ns(std::string("BM_Fuzzylite/") + name + "_resolution_100");
    if (ours) {
      std::printf("bar: %-8s one evaluation (2 inputs, 49 rules) %8.1f ns  (bar 1000 ns)  %s\n",
                  name, *ours, *ours <= 1000 ? "met" : "MISSED");
    }
    if (ours && theirs) {
      std::printf(
          "bar: %-8s fuzzylite (resolution 100) / Vireo = %.0f ns / %.0f ns = %.1fx  "
          "(bar 10x)  %s\n",
          name, *theirs, *ours, *theirs / *ours, *theirs / *ours >= 10 ? "met" : "MISSED");
    }
  }
  for (const char* name : {"pan", "tilt", "heading"}) {
    std::printf(
        "exactness: %-8s max |fuzzylite - Vireo| / output range: resolution 100 %.1e, "
        "10,000 %.1e, 100,000 %.1e\n",
        name, max_difference(name, 100), max_difference(name, 10'000),
        max_difference(name, 100'000));
  }
  return 0;
}
