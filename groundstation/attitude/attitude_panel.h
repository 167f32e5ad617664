/// @file
/// The attitude panel (the paper's Fig. 7 and Table 2, live): roll, pitch and yaw in degrees
/// against source time over a rolling window, each with the lines "vision" (the omni camera's
/// AttitudeEstimate; frames without an estimate are not plotted), "onboard" (the vehicle's
/// IMU/EKF, VehicleState) and "truth" (dashed, when the source has it); below them a table of
/// the vision line's RMSE and bias against onboard and truth over the visible window, the share
/// of valid frames and the last reason a frame was refused.
///
/// Vision yaw is relative (the compass starts at 0 on the agent's first frame). It is plotted
/// moved by one constant, chosen at the first vision yaw that has an onboard yaw around it, so
/// that the two lines coincide there: offset = onboard yaw - vision yaw at that sample. Yaw bias
/// and RMSE are therefore the compass's drift since then (and, against truth, plus the onboard
/// yaw error at that moment).
///
/// Points go into plain buffers at the message rate and to Qt Charts (and the table) every
/// kFlushMs while the panel is visible; hidden, the timer only trims the buffers, and showing the
/// panel flushes at once. makeSkylineOverlay() gives ThumbnailView the overlay that draws the
/// skyline of the frame on screen from the same stream of estimates. GUI thread only.
#pragma once

#include <QString>
#include <QWidget>

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "attitude/attitude_table.h"
#include "attitude/estimate_ring.h"
#include "charts/chart_clock.h"
#include "charts/time_chart.h"
#include "live/frame_overlay.h"
#include "protocol/schema.h"

class QLabel;
class QTableWidget;
class QTimer;

namespace vireo::gsattitude {

/// Line names in every chart.
inline constexpr char kVisionSource[] = "vision";
inline constexpr char kOnboardSource[] = "onboard";
inline constexpr char kTruthSource[] = "truth";

class AttitudePanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kFlushMs = 250;
  static constexpr double kDefaultWindowS = 60;
  /// Reference points farther apart than this are a dropout: not interpolated across.
  static constexpr double kMaxGapS = 0.5;
  /// Vision yaw waits this long (source time) for an onboard yaw to be offset by; after that it
  /// is plotted as it comes, relative to the compass's first frame.
  static constexpr double kYawOffsetWaitS = 2;

  explicit AttitudePanel(QWidget* parent = nullptr);
  ~AttitudePanel() override;

  /// The onboard attitude ("onboard") and, when valid, the truth ("truth") at state.stamp_ns.
  void addVehicleState(const protocol::VehicleState& state);
  /// One vision estimate: roll and pitch when valid, yaw when yaw_valid (offset, see above);
  /// counted for the table either way, and kept for the skyline overlay.
  void addEstimate(const protocol::AttitudeEstimate& estimate);
  /// Hands buffered points to the charts and recomputes the table now (the timer does it every
  /// kFlushMs while the panel is visible, and showing the panel does it).
  void flush();
  /// Forgets every point, the yaw offset, the table, the overlay's estimates and the time origin
  /// (new connection).
  void clear();
  void setWindowSeconds(double window_s) { window_s_ = window_s; }
  double windowSeconds() const { return window_s_; }

  gscharts::TimeChart& chart(Axis axis) { return *charts_[static_cast<int>(axis)]; }
  /// The table's numbers as of the last flush().
  const AttitudeTable& table() const { return table_; }
  /// Degrees added to the vision yaw; nullopt until chosen.
  std::optional<double> yawOffsetDeg() const { return yaw_offset_deg_; }
  /// Truth minus onboard yaw where the offset was fixed (nullopt without truth there).
  std::optional<double> truthAnchorDeg() const { return truth_anchor_deg_; }
  /// Chart time of a stamp: seconds since the first stamp after the last clear/restart.
  double chartTime(std::int64_t stamp_ns) const;
  std::uint64_t estimatesReceived() const { return estimates_received_; }
  std::uint64_t statesReceived() const { return states_received_; }
  /// The recent estimates the skyline overlay draws from.
  std::shared_ptr<const EstimateRing> recentEstimates() const { return ring_; }
  QTableWidget* tableWidget() const { return table_widget_; }
  /// The line under the table: valid share and last reason.
  QLabel* validityLabel() const { return validity_; }

  /// A skyline overlay for ThumbnailView::addOverlay, drawing from this panel's estimates (it
  /// may outlive the panel; it then keeps the last estimates).
  std::unique_ptr<gslive::FrameOverlay> makeSkylineOverlay() const;

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  /// The timer: flush() when visible, else only the buffers' upkeep (pending yaw, window trim).
  void tick();
  void acceptStamp(std::int64_t stamp_ns);
  void placePendingYaw();
  void setYawOffset(double offset_deg, bool from_onboard);
  void showTable();

  std::array<std::unique_ptr<gscharts::TimeChart>, kAxes> charts_;
  QTableWidget* table_widget_ = nullptr;
  QLabel* validity_ = nullptr;
  QTimer* timer_ = nullptr;
  std::shared_ptr<EstimateRing> ring_ = std::make_shared<EstimateRing>();
  double window_s_ = kDefaultWindowS;
  gscharts::ChartClock clock_;
  std::uint64_t estimates_received_ = 0;
  std::uint64_t states_received_ = 0;
  std::optional<double> yaw_offset_deg_;
  /// Truth minus onboard yaw at the sample that fixed the offset: the table's yaw against truth
  /// anchors the vision line to truth there (as vireo-score does), so it shows the compass's
  /// error and not the onboard yaw's error at that moment.
  std::optional<double> truth_anchor_deg_;
  std::vector<QPointF> pending_yaw_;  ///< (t_s, vision yaw deg) before the offset is known
  std::deque<FrameMark> marks_;       ///< the window's frames, for the valid share
  AttitudeTable table_;
};

}  // namespace vireo::gsattitude
