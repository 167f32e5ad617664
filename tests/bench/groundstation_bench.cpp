// vireo-bench-groundstation: the ground station's GUI under the demo's telemetry (issue 16's bar:
// <= 20 % of one core with every panel open, no event-loop stall over 30 ms, hidden panels next to
// nothing). The real MainWindow, without a link: its LinkWorker's signals are emitted as the io
// thread would queue them, in real time (the panels' flush timers run on the wall clock), with
// TrackingState at 30 Hz, AttitudeEstimate and StereoEstimate at 15 Hz, VehicleState at 20 Hz,
// AgentHealth at 10 Hz, link snapshots at 5 Hz and 10 fps omni thumbnails (one JPEG, encoded once,
// decoded per frame as the io thread does).
//
// Counters: cpu_pct = process CPU time (CLOCK_PROCESS_CPUTIME_ID) per simulated second, in % of
// one core; max_stall_ms = the longest single event delivered by the event loop (QApplication::
// notify at depth 0). Cases: every dock visible (the right-hand docks floated so none is a hidden
// tab), the default layout (Charts raised, the others tabbed behind), only the live view.
// Run pinned to one core: taskset -c 0 vireo-bench-groundstation (./vireo bench does).
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTemporaryDir>
#include <QTimer>

#include <algorithm>
#include <cstdint>
#include <ctime>
#include <memory>

#include "app/main_window.h"
#include "link/link.h"
#include "link/link_worker.h"
#include "recorded_flight.h"
#include "synthetic_telemetry.h"
#include "tuning/slot_tuner.h"
#include "tuning/tuner_panel.h"

namespace {

using namespace vireo;
namespace syn = gstest::synthetic;

/// Times every event the event loop hands out (nested deliveries are part of their outer one).
class TimingApplication : public QApplication {
 public:
  using QApplication::QApplication;
  bool notify(QObject* receiver, QEvent* event) override {
    if (depth_++ > 0) {
      const bool r = QApplication::notify(receiver, event);
      --depth_;
      return r;
    }
    QElapsedTimer t;
    t.start();
    const bool r = QApplication::notify(receiver, event);
    max_ns_ = std::max(max_ns_, t.nsecsElapsed());
    --depth_;
    return r;
  }
  void resetMax() { max_ns_ = 0; }
  double maxMs() const { return static_cast<double>(max_ns_) / 1e6; }

 private:
  int depth_ = 0;
  qint64 max_ns_ = 0;
};

TimingApplication* g_app = nullptr;

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) / 1e9;
}

enum class Layout { all_visible, default_layout, live_only };

/// Replays `seconds` of telemetry into `w` in real time, at 60 steps per simulated second.
void replay(gsapp::MainWindow& w, double t0_s, double seconds) {
  static const auto jpeg = syn::thumbnail_jpeg();
  gslink::LinkWorker* link = w.linkWorker();
  gslink::LinkSnapshot snapshot;
  snapshot.agent_text = QStringLiteral("127.0.0.1:47800");
  snapshot.local_port = 40000;
  snapshot.agent.heard = snapshot.agent.alive = snapshot.agent.confirmed = true;
  snapshot.agent.session_id = 42;
  snapshot.agent.vehicle_id = 1;
  const int steps = static_cast<int>(seconds * 60);
  const int first = static_cast<int>(t0_s * 60);
  QElapsedTimer wall;
  wall.start();
  QEventLoop loop;
  int n = first;
  QTimer step;
  step.setTimerType(Qt::PreciseTimer);
  QObject::connect(&step, &QTimer::timeout, &loop, [&] {
    // Every step due by now (a late timer catches up, as queued datagrams would).
    const int due = first + static_cast<int>(wall.nsecsElapsed() * 60 / 1'000'000'000);
    for (; n <= std::min(due, first + steps); ++n) {
      const double t = n / 60.0;
      if (n % 2 == 0) emit link->trackingStateReceived(syn::tracking(t, n / 2));
      if (n % 3 == 0) emit link->vehicleStateReceived(syn::vehicle_state(t));
      if (n % 4 == 0) {
        emit link->attitudeEstimateReceived(syn::attitude(t));
        emit link->stereoEstimateReceived(syn::stereo(t));
      }
      if (n % 6 == 0) {
        emit link->healthReceived(syn::health(t));
        emit link->thumbnailReceived(syn::thumbnail(t, n / 6, link::steady_now_ns(), jpeg));
      }
      if (n % 12 == 0) {
        snapshot.running_for_ms = static_cast<std::int64_t>(t * 1000);
        snapshot.agent.stats.counters.received = static_cast<std::uint64_t>(n) * 5;
        snapshot.agent.stats.counters.rtt_ms = 1.5f + static_cast<float>(n % 10) / 10;
        emit link->snapshotReady(snapshot);
      }
    }
    if (n > first + steps) loop.quit();
  });
  step.start(1000 / 60);
  loop.exec();
}

void arrange(gsapp::MainWindow& w, Layout layout) {
  const auto docks = w.findChildren<QDockWidget*>();
  for (QDockWidget* d : docks) {
    const QString name = d->objectName();
    switch (layout) {
      case Layout::all_visible:
        // Tabbed docks hide all but one tab; floated, each is its own visible window.
        if (name != QLatin1String("linkDock") && name != QLatin1String("eventLogDock")) {
          d->setFloating(true);
          d->resize(420, 760);
        }
        d->show();
        break;
      case Layout::default_layout:
        break;
      case Layout::live_only:
        d->hide();
        break;
    }
  }
}

void BM_GroundStationDemo(benchmark::State& state) {
  const auto layout = static_cast<Layout>(state.range(0));
  const double seconds = static_cast<double>(state.range(1));
  QTemporaryDir settings_dir;
  qputenv("VIREO_GS_SETTINGS", QDir(settings_dir.path()).filePath("gs.ini").toUtf8());
  gsapp::MainWindow w;
  w.resize(1280, 800);
  w.show();
  arrange(w, layout);
  // Warm-up: the first lines, labels and layouts are created before the measured part.
  replay(w, 0, 2);
  double cpu = 0, stall = 0, simulated = 0;
  double t0 = 2;
  for (auto _ : state) {
    g_app->resetMax();
    const double c0 = process_cpu_s();
    replay(w, t0, seconds);
    cpu += process_cpu_s() - c0;
    stall = std::max(stall, g_app->maxMs());
    simulated += seconds;
    t0 += seconds;
  }
  state.counters["cpu_pct"] = 100 * cpu / simulated;
  state.counters["cpu_ms_per_sim_s"] = 1000 * cpu / simulated;
  state.counters["max_stall_ms"] = stall;
  state.counters["bar_cpu_pct"] = 20;
  state.counters["bar_stall_ms"] = 30;
}
BENCHMARK(BM_GroundStationDemo)
    ->ArgNames({"layout", "sim_s"})
    ->Args({static_cast<int>(Layout::all_visible), 20})
    ->Args({static_cast<int>(Layout::default_layout), 20})
    ->Args({static_cast<int>(Layout::live_only), 20})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

// A flight recorded by the real agent (recorded_flight.h), replayed into the real window in real
// time with every dock visible, the Tuner among them, its cursors, rule heat and trail fed by
// the flight's TrackingState. Measured after the first 2 s.
void replay_recorded(gsapp::MainWindow& w, const bench::RecordedFlight& f, std::size_t& next,
                     double until_s) {
  gslink::LinkWorker* link = w.linkWorker();
  const auto until_ns = static_cast<std::int64_t>(until_s * 1e9);
  const std::int64_t from_ns = next < f.items.size() ? f.items[next].t_ns : until_ns;
  QElapsedTimer wall;
  wall.start();
  QEventLoop loop;
  QTimer step;
  step.setTimerType(Qt::PreciseTimer);
  QObject::connect(&step, &QTimer::timeout, &loop, [&] {
    const std::int64_t now = from_ns + wall.nsecsElapsed();
    for (; next < f.items.size() && f.items[next].t_ns <= std::min(now, until_ns); ++next) {
      std::visit(
          [&](const auto& m) {
            using T = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<T, protocol::VehicleState>) {
              emit link->vehicleStateReceived(m);
            } else if constexpr (std::is_same_v<T, protocol::TrackingState>) {
              emit link->trackingStateReceived(m);
            } else if constexpr (std::is_same_v<T, protocol::AttitudeEstimate>) {
              emit link->attitudeEstimateReceived(m);
            } else if constexpr (std::is_same_v<T, protocol::StereoEstimate>) {
              emit link->stereoEstimateReceived(m);
            } else if constexpr (std::is_same_v<T, protocol::AgentHealth>) {
              emit link->healthReceived(m);
            } else if constexpr (std::is_same_v<T, protocol::RecordingStatus>) {
              emit link->recordingStatusReceived(m);
            } else {
              gslink::ThumbnailFrame frame = m;
              frame.arrived_ns = link::steady_now_ns();
              emit link->thumbnailReceived(frame);
            }
          },
          f.items[next].what);
    }
    if (next >= f.items.size() || now >= until_ns) loop.quit();
  });
  step.start(1000 / 60);
  loop.exec();
}

void BM_GroundStationRecordedFlight(benchmark::State& state) {
  const double seconds = static_cast<double>(state.range(0));
  static QTemporaryDir dir;
  static const bench::RecordedFlight flight = bench::record_flight(
      VIREO_AGENT_PATH, VIREO_CONTROLLERS_DIR, dir.path().toStdString(), seconds + 2.5);
  QTemporaryDir settings_dir;
  qputenv("VIREO_GS_SETTINGS", QDir(settings_dir.path()).filePath("gs.ini").toUtf8());
  gsapp::MainWindow w;
  w.resize(1280, 800);
  w.show();
  arrange(w, Layout::all_visible);
  w.showPanel(QStringLiteral("tuner"));
  for (const protocol::ControllerFile& c : flight.controllers) {
    emit w.linkWorker()->controllerFileReceived(c);
  }
  const gstuning::SlotTuner* pan = w.tunerPanel()->tuner(0);
  int live_tracked = 0;  // TrackingStates the pan tuner drew as a tracked target
  QObject::connect(pan, &gstuning::SlotTuner::liveChanged,
                   [&] { live_tracked += pan->live().valid; });
  std::size_t next = 0;
  replay_recorded(w, flight, next, 2);  // warm-up: lines, labels, the tuner's pages
  double cpu = 0, stall = 0, simulated = 0;
  for (auto _ : state) {
    g_app->resetMax();
    const double c0 = process_cpu_s();
    const std::int64_t from_ns = flight.items[next].t_ns;
    replay_recorded(w, flight, next, 2 + seconds);
    cpu += process_cpu_s() - c0;
    stall = std::max(stall, g_app->maxMs());
    simulated += static_cast<double>(flight.items[next - 1].t_ns - from_ns) * 1e-9;
  }
  if (!pan->runningDefinition() || live_tracked < 100) {
    state.SkipWithError("the tuner did not get the flown pan controller and its live state");
  }
  state.counters["tuner_live_tracked"] = live_tracked;
  state.counters["cpu_pct"] = 100 * cpu / simulated;
  state.counters["max_stall_ms"] = stall;
  state.counters["replayed_s"] = simulated;
  state.counters["messages"] = static_cast<double>(next);
  state.counters["bar_cpu_pct"] = 20;
  state.counters["bar_stall_ms"] = 30;
}
BENCHMARK(BM_GroundStationRecordedFlight)
    ->ArgNames({"sim_s"})
    ->Arg(20)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  TimingApplication app(argc, argv);
  g_app = &app;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
