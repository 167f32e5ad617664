/// @file
/// The ground station's stereo panel (issue 5, the paper's Figs. 10-11 and Table 2): four charts
/// against source time over a rolling window — stereo height vs altitude, stereo x vs northing,
/// stereo y vs easting, stereo yaw vs IMU yaw — each with the lines "stereo", "onboard" (the
/// vehicle's IMU/EKF) and "truth" (dashed, when the source has it), and the error table below.
///
/// Frames: the stereo odometry reports x ahead, y right and yaw relative to its first frame's
/// level heading frame. The onboard and truth lines are made comparable as vireo-score does: the
/// start is the first motion-valid stereo frame after connecting that has a state at or before
/// it (so the state can be interpolated to its stamp); the reference's displacement
/// since then is rotated by its yaw at that moment, and its yaw is taken relative to that moment
/// (stereo_reference.h). Height is compared with altitude = -down (flat ground at down = 0).
///
/// Frames with valid = 0 are counted (valid %, last reason) but not plotted; x, y and yaw are
/// plotted only when the frame's motion was updated (motion_valid). Points are buffered at the
/// message rate and handed to Qt Charts, and the table recomputed, every kFlushMs while the panel
/// is visible; hidden, the timer only trims the buffers, and showing the panel flushes at once.
/// GUI thread only.
#pragma once

#include <QString>
#include <QWidget>

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>

#include "charts/chart_clock.h"
#include "charts/time_chart.h"
#include "protocol/schema.h"
#include "stereo/stereo_reference.h"
#include "stereo/stereo_table.h"

class QTimer;

namespace vireo::gsstereo {

enum class Plot { height_m = 0, x_m, y_m, yaw_deg };
inline constexpr int kPlots = 4;

class StereoPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kFlushMs = 250;
  static constexpr double kDefaultWindowS = 60;
  /// The start state is interpolated between two states at most this far apart; across a longer
  /// dropout the next motion-valid stereo frame becomes the start instead.
  static constexpr double kMaxStartGapS = 0.5;
  /// States kept for interpolating the start (the stereo frame may arrive before or after them).
  static constexpr double kStateHistoryS = 5;

  explicit StereoPanel(QWidget* parent = nullptr);
  ~StereoPanel() override;

  /// Altitude of the onboard state and the truth (each when valid); once the start is known,
  /// also their x, y and yaw in the stereo frame.
  void addVehicleState(const protocol::VehicleState& state);
  /// One stereo frame: counted; height plotted when valid, x, y, yaw when also motion_valid.
  void addEstimate(const protocol::StereoEstimate& estimate);
  /// Hands the buffered points to the charts and recomputes the table now (the timer does it
  /// every kFlushMs while the panel is visible, and showing the panel does it).
  void flush();
  /// Forgets every point, the start and the time origin (new connection).
  void clear();
  void setWindowSeconds(double window_s) { window_s_ = window_s; }
  double windowSeconds() const { return window_s_; }

  gscharts::TimeChart& chart(Plot p) { return *charts_[static_cast<int>(p)]; }
  /// The numbers of the table as of the last flush().
  const StereoTable& table() const { return table_; }
  ErrorTable* errorTable() const { return error_table_; }
  /// Chart time of a stamp: seconds since the first stamp after the last clear/restart.
  double chartTime(std::int64_t stamp_ns) const;
  /// The start the onboard (resp. truth) lines are formed from; nullopt until it is known.
  const std::optional<StartFrame>& onboardStart() const { return start_onboard_; }
  const std::optional<StartFrame>& truthStart() const { return start_truth_; }
  /// Source time of the start (the first motion-valid stereo frame used); nullopt until known.
  std::optional<std::int64_t> startStampNs() const;
  std::uint64_t estimatesReceived() const { return estimates_; }
  std::uint64_t statesReceived() const { return states_; }

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  struct StateRecord {
    std::int64_t stamp_ns = 0;
    std::optional<NedPose> onboard, truth;
  };
  struct FrameRecord {
    double t_s = 0;
    bool valid = false, motion_valid = false;
  };
  struct PendingStart {
    std::int64_t stamp_ns = 0;
    LevelPose stereo;
  };

  /// The timer: flush() when visible, else only trim the buffers to the window.
  void tick();
  void acceptStamp(std::int64_t stamp_ns);
  void tryStart();
  void plotReferences(const StateRecord& state);
  void plotReference(const QString& source, double t_s, const StartFrame& start,
                     const NedPose& now);
  void updateTable(double t_min_s);

  std::array<std::unique_ptr<gscharts::TimeChart>, kPlots> charts_;
  ErrorTable* error_table_ = nullptr;
  QTimer* timer_ = nullptr;
  double window_s_ = kDefaultWindowS;
  gscharts::ChartClock clock_;
  std::uint64_t estimates_ = 0;
  std::uint64_t states_ = 0;

  std::deque<StateRecord> history_;  ///< the last kStateHistoryS of states, oldest first
  std::optional<PendingStart> pending_;
  bool started_ = false;
  std::int64_t start_ns_ = 0;
  std::optional<StartFrame> start_onboard_, start_truth_;

  std::deque<FrameRecord> frames_;  ///< stereo frames in the window, oldest first
  std::optional<protocol::StereoEstimate> latest_;
  QString last_invalid_reason_;
  std::optional<double> last_invalid_t_s_;
  StereoTable table_;
};

}  // namespace vireo::gsstereo
