// The tuner's page under a vertex drag with the live cursors running (issue 16's bar: a drag
// redraws at >= 30 frames/s): one frame = one mouse move of the output's sector handle (the real
// VariableView, through the SlotTuner: validation, undo step, surface recomputed with the shared
// engine, change against the running version) + one 30 Hz TrackingState (cursors, rule heat,
// trail) + a repaint of the whole page. The tracking states are recorded: 8 s of the manual
// scenario flown by the real agent with a mark tracked (recorded_flight.h), replayed in a loop.
#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QCryptographicHash>
#include <QImage>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzzyview/variable_view.h"
#include "recorded_flight.h"
#include "tuning/slot_page.h"
#include "tuning/slot_tuner.h"

namespace {

using namespace vireo;

std::string pan_text() {
  std::ifstream in(std::string(VIREO_CONTROLLERS_DIR) + "/pan.json", std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// What the link feeds a tuner when v1 of the shipped pan controller runs.
void feed_running(gstuning::SlotTuner& tuner) {
  const std::string text = pan_text();
  const QByteArray sha =
      QCryptographicHash::hash(QByteArray::fromStdString(text), QCryptographicHash::Sha256);
  protocol::AgentHealth h;
  h.controllers.push_back({"pan", 1, std::vector<std::uint8_t>(sha.begin(), sha.end()), 1});
  tuner.onHealth(h);
  protocol::ControllerFile f;
  f.info = {"pan", 1, 1, std::vector<std::uint8_t>(sha.begin(), sha.end()), {{1}}, 0};
  f.text = text;
  tuner.onControllerFile(f);
}

// The TrackingStates of a recorded flight in which the target is tracked or coasting.
const std::vector<protocol::TrackingState>& recorded_tracking() {
  static QTemporaryDir dir;
  static const std::vector<protocol::TrackingState> states = [] {
    const auto flight =
        bench::record_flight(VIREO_AGENT_PATH, VIREO_CONTROLLERS_DIR, dir.path().toStdString(), 8);
    std::vector<protocol::TrackingState> out;
    for (const auto& item : flight.items) {
      const auto* t = std::get_if<protocol::TrackingState>(&item.what);
      if (t && (t->state == 1 || t->state == 2)) out.push_back(*t);
    }
    if (out.size() < 60) throw std::runtime_error("the recorded flight tracked nothing");
    return out;
  }();
  return states;
}

protocol::TrackingState tracking_at(int frame) {
  const auto& states = recorded_tracking();
  protocol::TrackingState t = states[static_cast<std::size_t>(frame) % states.size()];
  t.stamp_ns = frame * 33'333'333LL;  // one clock for the trail across the loop's turns
  return t;
}

void BM_TunerPageDragFrame(benchmark::State& state) {
  recorded_tracking();  // the recording, before the timing
  gstuning::SlotTuner tuner(QStringLiteral("pan"));
  gstuning::SlotPage page(tuner);
  page.resize(1400, 800);
  page.show();
  feed_running(tuner);
  QCoreApplication::processEvents();  // lay out the variables' views the file just made
  gsfuzzyview::VariableView* output = page.variableView(2);
  QImage target(page.size(), QImage::Format_ARGB32_Premultiplied);
  const QPoint grab = output->sectorHandlePosition().toPoint();
  QTest::mousePress(output, Qt::LeftButton, {}, grab);
  int frame = 0;
  int edits = 0;
  QObject::connect(&tuner, &gstuning::SlotTuner::editedChanged, [&edits] { ++edits; });
  for (auto _ : state) {
    // Back and forth over 20 px: every move changes the sector.
    const int dx = (frame % 40 < 20) ? frame % 20 : 20 - frame % 20;
    QTest::mouseMove(output, grab + QPoint(dx + 1, 0));
    tuner.onTracking(tracking_at(frame++));
    page.render(&target);
    benchmark::DoNotOptimize(target.constBits());
  }
  QTest::mouseRelease(output, Qt::LeftButton, {}, grab);
  if (!tuner.canUndo()) state.SkipWithError("the drag changed nothing");
  state.counters["edits_per_frame"] =
      static_cast<double>(edits) / static_cast<double>(state.iterations());
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TunerPageDragFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// The live cursors alone (no drag): what a shown tuner costs per TrackingState.
void BM_TunerPageLiveFrame(benchmark::State& state) {
  recorded_tracking();
  gstuning::SlotTuner tuner(QStringLiteral("pan"));
  gstuning::SlotPage page(tuner);
  page.resize(1400, 800);
  page.show();
  feed_running(tuner);
  QCoreApplication::processEvents();
  QImage target(page.size(), QImage::Format_ARGB32_Premultiplied);
  int frame = 0;
  for (auto _ : state) {
    tuner.onTracking(tracking_at(frame++));
    page.render(&target);
    benchmark::DoNotOptimize(target.constBits());
  }
}
BENCHMARK(BM_TunerPageLiveFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
