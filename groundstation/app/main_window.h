/// @file
/// The ground station's main window: the live picture with its thumbnail controls in the centre;
/// the "Link" panel and the "Vehicle" health (tabbed, left); the "Charts", "Attitude" (vision vs
/// IMU), "Stereo" (height and motion) and "Tracking" (template, pixel error, controllers) tabbed
/// on the right; the "Event log" (bottom) as docks (layout and geometry saved on close, restored on
/// start); and the Link menu (connect, disconnect, commands).
#pragma once

#include <QByteArray>
#include <QMainWindow>
#include <QString>

#include <optional>

#include "link/command_report.h"
#include "link/link_snapshot.h"
#include "link/link_target.h"
#include "protocol/schema.h"

class QAction;
class QCloseEvent;
class QDockWidget;
class QLabel;

namespace vireo::gslink {
class LinkWorker;
}
namespace vireo::gslive {
class LivePanel;
}
namespace vireo::gscharts {
class ChartsView;
}
namespace vireo::gsattitude {
class AttitudePanel;
}
namespace vireo::gsstereo {
class StereoPanel;
}
namespace vireo::gstracking {
class TrackingPanel;
}
namespace vireo::gstuning {
class TunerPanel;
}
namespace vireo::gsrecording {
class GroundRecording;
}

namespace vireo::gsapp {

class ConnectionDialog;
class EventLog;
class LinkPanel;
class VehicleView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// At start: connects to `agent` with `key_file` where given, else to the remembered
  /// connection; opens the connection dialog when neither is complete or the remembered one fails.
  /// Then starts recording, unless the operator turned it off (remembered) or setRecording() did.
  void startup(const QString& agent, const QString& key_file);
  /// Before startup(): --no-record (`on` false) and --record-dir (`folder`, "" = as remembered).
  void setRecording(bool on, const QString& folder);
  /// Recording > Record: a new dated file in the recording folder, or stop. Remembered.
  void startRecording();
  void stopRecording();
  /// The recording folder: remembered, else recorder::default_log_dir().
  QString recordingFolder() const;
  /// Validates and (re)connects; remembers the connection when it is valid. Returns "" or the
  /// reason it is not valid (also logged).
  QString connectToAgent(const QString& agent, const QString& key_file);
  void connectToTarget(const gslink::LinkTarget& target);
  void disconnectFromAgent();
  /// Link > Connect...: non-modal-blocking (open(), not exec()), prefilled with the remembered
  /// connection and showing `error` if given.
  void openConnectionDialog(const QString& error = {});
  /// Sends CommandKind::set_health_rate; the request and, later, the agent's ack are logged.
  void requestHealthRate(double rate_hz);
  /// Raises the panel `name` (charts, attitude, stereo, tracking, tuner); false if unknown.
  bool showPanel(const QString& name);
  /// Watches `camera`: sends set_thumbnails for it (the agent's width, quality and rate) as soon
  /// as an AgentHealth lists it and the agent streams another camera, once per connection.
  void watchCamera(const QString& camera);
  /// Sends CommandKind::set_thumbnails (what the thumbnail controls ask for); logged the same way.
  void requestThumbnails(const protocol::SetThumbnails& settings);

  LinkPanel* linkPanel() const { return link_panel_; }
  EventLog* eventLog() const { return event_log_; }
  VehicleView* vehicleView() const { return vehicle_view_; }
  gslive::LivePanel* livePanel() const { return live_; }
  gscharts::ChartsView* chartsView() const { return charts_; }
  gsattitude::AttitudePanel* attitudePanel() const { return attitude_; }
  gsstereo::StereoPanel* stereoPanel() const { return stereo_; }
  gstracking::TrackingPanel* trackingPanel() const { return tracking_; }
  gstuning::TunerPanel* tunerPanel() const { return tuner_; }
  gslink::LinkWorker* linkWorker() const { return worker_; }
  gsrecording::GroundRecording* recording() const { return recording_; }
  QLabel* recordingLabel() const { return recording_label_; }
  QLabel* agentLogLabel() const { return agent_log_label_; }
  /// The last command report received (for tests and the status bar).
  const gslink::CommandReport& lastCommandReport() const { return last_report_; }

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildDocks();
  /// A dock on the right, tabbed with the charts.
  QDockWidget* addRightTab(const QString& title, const QString& name, QWidget* body);
  void makeRoomForTuner();
  void clearLiveData();
  void buildMenus();
  void restoreLayout();
  void saveLayout();
  void askHealthRate();
  void onSnapshot(const gslink::LinkSnapshot& snapshot);
  void onCommandReport(const gslink::CommandReport& report);
  void onHealth(const protocol::AgentHealth& health);
  void log(const QString& line);
  void updateRecordingStatus();

  gslink::LinkWorker* worker_ = nullptr;
  VehicleView* vehicle_view_ = nullptr;
  gslive::LivePanel* live_ = nullptr;
  gscharts::ChartsView* charts_ = nullptr;
  QDockWidget* vehicle_dock_ = nullptr;
  QDockWidget* charts_dock_ = nullptr;
  gsattitude::AttitudePanel* attitude_ = nullptr;
  QDockWidget* attitude_dock_ = nullptr;
  gsstereo::StereoPanel* stereo_ = nullptr;
  QDockWidget* stereo_dock_ = nullptr;
  gstracking::TrackingPanel* tracking_ = nullptr;
  QDockWidget* tracking_dock_ = nullptr;
  gstuning::TunerPanel* tuner_ = nullptr;
  QDockWidget* tuner_dock_ = nullptr;
  LinkPanel* link_panel_ = nullptr;
  EventLog* event_log_ = nullptr;
  QDockWidget* link_dock_ = nullptr;
  QDockWidget* log_dock_ = nullptr;
  QLabel* status_label_ = nullptr;
  gsrecording::GroundRecording* recording_ = nullptr;
  QLabel* recording_label_ = nullptr;
  QLabel* agent_log_label_ = nullptr;  ///< the agent's RecordingStatus
  QAction* record_action_ = nullptr;
  std::optional<protocol::RecordingStatus> agent_recording_;  ///< the latest from the agent
  bool record_at_start_ = true;
  QString record_folder_;  ///< --record-dir; "" = as remembered
  ConnectionDialog* dialog_ = nullptr;
  QByteArray default_state_;
  float last_health_rate_hz_ = 10;
  QString watch_camera_;
  bool watch_camera_asked_ = false;
  gslink::CommandReport last_report_;
};

}  // namespace vireo::gsapp
