/// @file
/// The "Tracking" dock: the tracker's state in one line (state, features, match score, reason),
/// a Release button, a checkable "Heading control" switch (showing the agent's heading_enabled,
/// and asking for a change when clicked), and four charts against source time over a rolling
/// window: the pixel error u and v (the paper's Figs. 16-19), the platform controllers' outputs
/// pan_move and tilt_move (counts/frame), the heading controller's output (rad; Figs. 23-27) and
/// the servo commands pan and tilt (0..255).
///
/// attachTo() puts a TemplateSelector and a TrackingOverlay on the live picture; their requests
/// come out of this panel's signals, and connectCommands() turns them into LinkWorker commands.
/// Points are buffered at the message rate (30 Hz) and handed to Qt Charts every kFlushMs while the
/// panel is visible; hidden, the timer only trims the buffers and the status line waits, and
/// showing the panel brings both up to date at once.
/// GUI thread only.
#pragma once

#include <QPointer>
#include <QString>
#include <QWidget>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "charts/chart_clock.h"
#include "charts/time_chart.h"
#include "protocol/schema.h"
#include "tracking/template_selector.h"
#include "tracking/tracking_state_ring.h"

class QElapsedTimer;
class QLabel;
class QPushButton;
class QTimer;

namespace vireo::gslink {
class LinkWorker;
}
namespace vireo::gslive {
class ThumbnailView;
}

namespace vireo::gstracking {

/// The panel's charts and the names of their lines.
enum class TrackingChart {
  pixel_error_px = 0,  ///< "u_px", "v_px": err_u/err_v controller inputs, only while tracking
  platform_cnt,        ///< "pan_move", "tilt_move": pan/tilt controller outputs, counts/frame
  heading_rad,         ///< "heading_change": heading controller output, rad
  servo_cmd,           ///< "pan", "tilt": servo commands, 0..255
};
inline constexpr int kTrackingCharts = 4;

class TrackingPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kFlushMs = 250;
  static constexpr double kDefaultWindowS = 60;
  /// After a click the switch shows the requested position until the stream agrees, or this
  /// long (then the stream's value wins: the command was rejected or lost).
  static constexpr int kHeadingPendingMs = 3000;

  explicit TrackingPanel(QWidget* parent = nullptr);
  ~TrackingPanel() override;

  /// One TrackingState (LinkWorker::trackingStateReceived): status line, switch, charts, and the
  /// ring the overlay draws from.
  void addTrackingState(const protocol::TrackingState& state);
  /// Forgets the states, the charts and the time origin (new connection).
  void clear();
  /// Hands the buffered points to the charts now (the timer does it every kFlushMs while the
  /// panel is visible, and showing the panel does it).
  void flush();
  /// Installs a TemplateSelector and a TrackingOverlay on `view` (once per view). The selector's
  /// selections and right-click releases come out as selectRequested / releaseRequested.
  void attachTo(gslive::ThumbnailView* view);
  /// Sends this panel's requests to the agent through `worker` (LinkWorker::sendCommand with
  /// select_command / release_command / heading_command). The lead's one-line wiring.
  void connectCommands(gslink::LinkWorker* worker);

  // For tests and the window:
  /// The status line of the newest state (the label shows it whenever the panel is visible).
  QString statusText() const;
  /// What became of the operator's last drag ("requested: 301,220 36x36 px on cam_track frame 812",
  /// or the reason nothing was sent).
  QString selectionText() const;
  QPushButton* releaseButton() const { return release_; }
  QPushButton* headingSwitch() const { return heading_; }
  gscharts::TimeChart& chart(TrackingChart c) { return *charts_[static_cast<int>(c)]; }
  /// The selector installed by attachTo(); null before, or once its view is gone.
  TemplateSelector* selector() const { return selector_; }
  const TrackingStateRing& states() const { return *ring_; }
  std::uint64_t statesReceived() const { return received_; }
  /// Chart time of a stamp: seconds since the first stamp after the last clear/restart.
  double chartTime(std::int64_t stamp_ns) const;
  void setWindowSeconds(double window_s) { window_s_ = window_s; }

 signals:
  void selectRequested(const vireo::protocol::SelectTemplate& selection);
  void releaseRequested();
  void headingControlRequested(bool enabled);

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  /// The timer: flush() when visible, else only trim the buffers to the window.
  void tick();
  /// Puts status_text_ and its colour on the status label (a label's text change re-lays out the
  /// panel, so a hidden panel's waits for showEvent).
  void showStatus();
  void onSelected(const protocol::SelectTemplate& s);
  void onRefused(const QString& reason);
  void onHeadingClicked(bool checked);
  void showHeading(bool enabled);

  QLabel* status_ = nullptr;
  QString status_text_;
  std::optional<std::uint8_t> status_state_;  ///< the tracker state status_text_ is of
  QLabel* selection_ = nullptr;
  QPushButton* release_ = nullptr;
  QPushButton* heading_ = nullptr;
  std::array<std::unique_ptr<gscharts::TimeChart>, kTrackingCharts> charts_;
  QTimer* timer_ = nullptr;
  std::unique_ptr<QElapsedTimer> heading_pending_since_;
  std::optional<bool> heading_pending_;
  std::shared_ptr<TrackingStateRing> ring_;
  QPointer<TemplateSelector> selector_;
  double window_s_ = kDefaultWindowS;
  gscharts::ChartClock clock_;
  std::uint64_t received_ = 0;
};

}  // namespace vireo::gstracking
