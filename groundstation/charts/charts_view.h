/// @file
/// The "Charts" dock: roll, pitch, yaw (deg) and altitude (m, = -down) against source time over
/// a rolling window, one line per source: the vehicle's onboard IMU/EKF solid, the truth (when
/// the source has it) dashed. Later estimators (vision attitude, stereo height) join with
/// addSample() under their own source name and become one more line in the same charts.
///
/// Points are appended at the message rate (VehicleState, 20 Hz) into plain buffers and given to
/// Qt Charts in batches every kFlushMs, so drawing cost does not grow with the message rate. While
/// the view is hidden (a tab behind another, a closed dock) the timer only trims the buffers; Qt
/// Charts gets them when the view is shown, so a hidden view costs next to nothing and a shown
/// one is at once up to date. GUI thread only.
#pragma once

#include <QString>
#include <QWidget>

#include <array>
#include <cstdint>
#include <memory>

#include "charts/chart_clock.h"
#include "charts/time_chart.h"
#include "protocol/schema.h"

class QTimer;

namespace vireo::gscharts {

enum class Quantity { roll_deg = 0, pitch_deg, yaw_deg, altitude_m };
inline constexpr int kQuantities = 4;

class ChartsView : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kFlushMs = 250;
  static constexpr double kDefaultWindowS = 60;

  explicit ChartsView(QWidget* parent = nullptr);
  ~ChartsView() override;

  /// Adds the onboard state ("onboard") and, when valid, the truth ("truth") at state.stamp_ns.
  void addVehicleState(const protocol::VehicleState& state);
  /// Adds one value of `quantity` (degrees or metres) from `source` at source time `stamp_ns`.
  void addSample(Quantity quantity, const QString& source, std::int64_t stamp_ns, double value);
  /// Hands the buffered points to the charts now (the timer does it every kFlushMs while the
  /// view is visible, and showing the view does it).
  void flush();
  /// Forgets every point and the time origin (new connection).
  void clear();
  void setWindowSeconds(double window_s) { window_s_ = window_s; }
  double windowSeconds() const { return window_s_; }

  TimeChart& chart(Quantity q) { return *charts_[static_cast<int>(q)]; }
  /// Chart time of a stamp: seconds since the first stamp after the last clear/restart.
  double chartTime(std::int64_t stamp_ns) const;
  /// States received since the last clear.
  std::uint64_t statesReceived() const { return states_; }

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  bool acceptStamp(std::int64_t stamp_ns);
  /// The timer: flush() when visible, else only trim the buffers to the window.
  void tick();

  std::array<std::unique_ptr<TimeChart>, kQuantities> charts_;
  QTimer* timer_ = nullptr;
  double window_s_ = kDefaultWindowS;
  ChartClock clock_;
  std::uint64_t states_ = 0;
};

}  // namespace vireo::gscharts
