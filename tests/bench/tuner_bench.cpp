// vireo-bench-tuner: the fuzzy tuner's surface and its view. The bar: an edit's surface
// within 20 ms, compile included (BM_CompileAndSurface: compile + 100 x 100 surface + difference
// against the running surface). The view: setSurface + render at 400 x 300, and one 30 Hz
// operating point + render with a 150-point trail.
// Run pinned to one core: taskset -c 0 vireo-bench-tuner (./vireo bench does).
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QImage>
#include <QtGlobal>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzzy/controller.h"
#include "fuzzy_io/formats.h"
#include "fuzzyview/surface.h"
#include "fuzzyview/surface_view.h"
#include "fuzzyview/variable_view.h"

namespace {

using namespace vireo;

const fuzzy::Definition& pan_definition() {
  static const fuzzy::Definition d = [] {
    auto file = fuzzy_io::read_file(std::string(VIREO_CONTROLLERS_DIR) + "/pan.json");
    if (!file) std::abort();
    return file->definition;
  }();
  return d;
}

const fuzzy::Controller& pan() {
  static const fuzzy::Controller c = [] {
    auto r = fuzzy::Controller::compile(pan_definition());
    if (!r) std::abort();
    return std::move(*r);
  }();
  return c;
}

void BM_SurfacePan100x100(benchmark::State& state) {
  for (auto _ : state) {
    const gsfuzzyview::Surface s = gsfuzzyview::compute_surface(pan(), 100);
    benchmark::DoNotOptimize(s.z.data());
  }
  state.counters["evaluations"] = 10000;
  state.counters["bar_ms"] = 20;
}
BENCHMARK(BM_SurfacePan100x100)->Unit(benchmark::kMillisecond);

void BM_CompileAndSurface(benchmark::State& state) {
  const gsfuzzyview::Surface running = gsfuzzyview::compute_surface(pan(), 100);
  fuzzy::Definition edited = pan_definition();
  edited.outputs[0].layout->sector = 0.4;
  edited.version = 2;
  for (auto _ : state) {
    auto c = fuzzy::Controller::compile(edited);  // copies the definition, as an edit would
    if (!c) std::abort();
    const auto change = gsfuzzyview::difference(gsfuzzyview::compute_surface(*c, 100), running);
    benchmark::DoNotOptimize(change->max_abs_change);
  }
  state.counters["bar_ms"] = 20;
}
BENCHMARK(BM_CompileAndSurface)->Unit(benchmark::kMillisecond);

void BM_SurfaceViewRender(benchmark::State& state) {
  const gsfuzzyview::Surface s = gsfuzzyview::compute_surface(pan(), 100);
  gsfuzzyview::SurfaceView view;
  view.resize(400, 300);
  QImage target(view.size(), QImage::Format_ARGB32_Premultiplied);
  for (auto _ : state) {
    view.setSurface(s, "err_u_px [px]", "derr_u_px_per_frame [px/frame]", "pan_cnt [count/frame]");
    view.render(&target);
    benchmark::DoNotOptimize(target.constBits());
  }
}
BENCHMARK(BM_SurfaceViewRender)->Unit(benchmark::kMicrosecond);

void BM_SurfaceViewTrailPaint(benchmark::State& state) {
  gsfuzzyview::SurfaceView view;
  view.resize(400, 300);
  view.setSurface(gsfuzzyview::compute_surface(pan(), 100), "err_u_px [px]",
                  "derr_u_px_per_frame [px/frame]", "pan_cnt [count/frame]");
  QImage target(view.size(), QImage::Format_ARGB32_Premultiplied);
  constexpr std::int64_t kFrame = 1'000'000'000 / 30;
  std::int64_t j = 0;
  // A target circling the middle: 150 points (5 s at 30 Hz) before timing starts.
  auto point = [&] {
    const double a = 0.07 * static_cast<double>(j);
    view.addOperatingPoint(200 * std::cos(a), 150 * std::sin(1.3 * a), j * kFrame);
    ++j;
  };
  while (view.trailSize() < 150) point();
  for (auto _ : state) {
    point();
    view.render(&target);
    benchmark::DoNotOptimize(target.constBits());
  }
  state.counters["trail_points"] = static_cast<double>(view.trailSize());
}
BENCHMARK(BM_SurfaceViewTrailPaint)->Unit(benchmark::kMicrosecond);

// A variable view of the pan input (7 trapezoids, sector and plateau handles) rendered after a
// cursor move (the live value: the cached layer and one line) and after a selection change
// (everything repainted). Moved here from a timed unit test: speed is a benchmark's.
void BM_VariableViewCursorPaint(benchmark::State& state) {
  gsfuzzyview::VariableView view;
  view.resize(480, 220);
  view.setVariable(pan_definition().inputs.at(0));
  view.setSelectedTerm(3);
  QImage target(view.size(), QImage::Format_ARGB32_Premultiplied);
  int i = 0;
  for (auto _ : state) {
    view.setCursor(++i % 400 * 0.5);
    view.render(&target);
    benchmark::DoNotOptimize(target.constBits());
  }
}
BENCHMARK(BM_VariableViewCursorPaint)->Unit(benchmark::kMicrosecond);

void BM_VariableViewFullPaint(benchmark::State& state) {
  gsfuzzyview::VariableView view;
  view.resize(480, 220);
  view.setVariable(pan_definition().inputs.at(0));
  QImage target(view.size(), QImage::Format_ARGB32_Premultiplied);
  int i = 0;
  for (auto _ : state) {
    view.setSelectedTerm(++i % 2 ? 2 : 3);
    view.render(&target);
    benchmark::DoNotOptimize(target.constBits());
  }
}
BENCHMARK(BM_VariableViewFullPaint)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  // The widget benchmarks need a QApplication; offscreen, so no display is needed.
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  int qt_argc = 1;
  QApplication app(qt_argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
