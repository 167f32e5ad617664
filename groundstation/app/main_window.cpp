#include "app/main_window.h"

#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QGuiApplication>
#include <QInputDialog>
#include <QKeySequence>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QScreen>
#include <QScrollArea>
#include <QStatusBar>
#include <QTimer>

#include "app/connection_dialog.h"
#include "app/event_log.h"
#include "app/link_panel.h"
#include "app/settings.h"
#include "app/vehicle_view.h"
#include "attitude/attitude_panel.h"
#include "charts/charts_view.h"
#include "link/command_text.h"
#include "link/link_worker.h"
#include "live/live_panel.h"
#include "live/thumbnail_controls.h"
#include "live/thumbnail_view.h"
#include "protocol/codec.h"
#include "recorder/log_paths.h"
#include "recording/ground_recording.h"
#include "stereo/stereo_panel.h"
#include "tracking/tracking_panel.h"
#include "tuning/tuner_panel.h"

namespace vireo::gsapp {

namespace {
const QString kGeometryKey = QStringLiteral("window/geometry");
const QString kStateKey = QStringLiteral("window/state");
const QString kRecordFolderKey = QStringLiteral("recording/folder");
const QString kRecordOnKey = QStringLiteral("recording/on");
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(tr("Vireo ground station"));
  worker_ = new gslink::LinkWorker(this);
  recording_ = new gsrecording::GroundRecording(*worker_, this);
  live_ = new gslive::LivePanel(this);
  setCentralWidget(live_);
  buildDocks();
  buildMenus();
  status_label_ = new QLabel(tr("not connected"), this);
  statusBar()->addPermanentWidget(status_label_);
  recording_label_ = new QLabel(this);
  statusBar()->addPermanentWidget(recording_label_);
  agent_log_label_ = new QLabel(this);
  agent_log_label_->setVisible(false);
  statusBar()->addPermanentWidget(agent_log_label_);
  connect(recording_, &gsrecording::GroundRecording::stateChanged, this,
          &MainWindow::updateRecordingStatus);
  connect(worker_, &gslink::LinkWorker::recordingStatusReceived, this,
          [this](const protocol::RecordingStatus& r) { agent_recording_ = r; });
  auto* recording_timer = new QTimer(this);
  connect(recording_timer, &QTimer::timeout, this, &MainWindow::updateRecordingStatus);
  recording_timer->start(1000);
  updateRecordingStatus();

  connect(worker_, &gslink::LinkWorker::eventLine, this, &MainWindow::log);
  connect(worker_, &gslink::LinkWorker::snapshotReady, this, &MainWindow::onSnapshot);
  connect(worker_, &gslink::LinkWorker::healthReceived, this, &MainWindow::onHealth);
  connect(worker_, &gslink::LinkWorker::vehicleStateReceived, charts_,
          &gscharts::ChartsView::addVehicleState);
  connect(worker_, &gslink::LinkWorker::vehicleStateReceived, attitude_,
          &gsattitude::AttitudePanel::addVehicleState);
  connect(worker_, &gslink::LinkWorker::attitudeEstimateReceived, attitude_,
          &gsattitude::AttitudePanel::addEstimate);
  connect(worker_, &gslink::LinkWorker::vehicleStateReceived, stereo_,
          &gsstereo::StereoPanel::addVehicleState);
  connect(worker_, &gslink::LinkWorker::stereoEstimateReceived, stereo_,
          &gsstereo::StereoPanel::addEstimate);
  connect(worker_, &gslink::LinkWorker::trackingStateReceived, tracking_,
          &gstracking::TrackingPanel::addTrackingState);
  // Overlays over the live picture: each draws only over its own camera's frames.
  live_->view()->addOverlay(attitude_->makeSkylineOverlay());
  tracking_->attachTo(live_->view());
  tracking_->connectCommands(worker_);
  tuner_->connectTo(worker_);
  connect(tuner_, &gstuning::TunerPanel::eventLine, this, &MainWindow::log);
  connect(worker_, &gslink::LinkWorker::thumbnailReceived, live_->view(),
          &gslive::ThumbnailView::showThumbnail);
  connect(live_->controls(), &gslive::ThumbnailControls::requested, this,
          &MainWindow::requestThumbnails);
  connect(worker_, &gslink::LinkWorker::commandReport, this, &MainWindow::onCommandReport);
  connect(worker_, &gslink::LinkWorker::linkFailed, this, [this](const QString& reason) {
    link_panel_->showNotConnected();
    status_label_->setText(reason);
  });

  // First start: fill a laptop screen (up to 1280 x 800); later starts restore the saved geometry.
  if (const QScreen* screen = QGuiApplication::primaryScreen()) {
    const QRect available = screen->availableGeometry();
    resize(available.size().boundedTo(QSize(1280, 800)));
    move(available.topLeft());
  } else {
    resize(1200, 760);
  }
  default_state_ = saveState();
  restoreLayout();
}

MainWindow::~MainWindow() = default;

void MainWindow::buildDocks() {
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks);
  link_panel_ = new LinkPanel(this);
  link_dock_ = new QDockWidget(tr("Link"), this);
  link_dock_->setObjectName(QStringLiteral("linkDock"));
  // Scrolls rather than forcing a window taller than a laptop screen.
  auto* link_scroll = new QScrollArea(this);
  link_scroll->setWidget(link_panel_);
  link_scroll->setWidgetResizable(true);
  link_scroll->setFrameShape(QFrame::NoFrame);
  link_scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  link_dock_->setWidget(link_scroll);
  link_dock_->setMinimumWidth(link_panel_->minimumSizeHint().width() + 24);
  // The link panel takes the whole left side, the charts the whole right side; the event log
  // sits under the live picture.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
  addDockWidget(Qt::LeftDockWidgetArea, link_dock_);

  vehicle_view_ = new VehicleView(this);
  vehicle_dock_ = new QDockWidget(tr("Vehicle"), this);
  vehicle_dock_->setObjectName(QStringLiteral("vehicleDock"));
  auto* vehicle_scroll = new QScrollArea(this);
  vehicle_scroll->setWidget(vehicle_view_);
  vehicle_scroll->setWidgetResizable(true);
  vehicle_scroll->setFrameShape(QFrame::NoFrame);
  vehicle_dock_->setWidget(vehicle_scroll);
  addDockWidget(Qt::LeftDockWidgetArea, vehicle_dock_);
  tabifyDockWidget(link_dock_, vehicle_dock_);
  link_dock_->raise();

  charts_ = new gscharts::ChartsView(this);
  charts_dock_ = new QDockWidget(tr("Charts"), this);
  charts_dock_->setObjectName(QStringLiteral("chartsDock"));
  // In a scroll area like the panels tabbed with it, so that the tuner below can take the height.
  auto* charts_scroll = new QScrollArea(this);
  charts_scroll->setWidget(charts_);
  charts_scroll->setWidgetResizable(true);
  charts_scroll->setFrameShape(QFrame::NoFrame);
  charts_dock_->setWidget(charts_scroll);
  addDockWidget(Qt::RightDockWidgetArea, charts_dock_);

  // The estimators' panels, tabbed with the charts: one is looked at at a time.
  attitude_ = new gsattitude::AttitudePanel(this);
  attitude_dock_ = addRightTab(tr("Attitude"), QStringLiteral("attitudeDock"), attitude_);
  stereo_ = new gsstereo::StereoPanel(this);
  stereo_dock_ = addRightTab(tr("Stereo"), QStringLiteral("stereoDock"), stereo_);
  tracking_ = new gstracking::TrackingPanel(this);
  tracking_dock_ = addRightTab(tr("Tracking"), QStringLiteral("trackingDock"), tracking_);
  charts_dock_->raise();

  event_log_ = new EventLog(this);
  log_dock_ = new QDockWidget(tr("Event log"), this);
  log_dock_->setObjectName(QStringLiteral("eventLogDock"));
  log_dock_->setWidget(event_log_);
  addDockWidget(Qt::BottomDockWidgetArea, log_dock_);
  // The tuner wants width (variables beside the surface): tabbed with the event log, under the
  // picture, raised when the operator tunes.
  tuner_ = new gstuning::TunerPanel(this);
  tuner_dock_ = new QDockWidget(tr("Tuner"), this);
  tuner_dock_->setObjectName(QStringLiteral("tunerDock"));
  auto* tuner_scroll = new QScrollArea(this);  // a laptop screen is smaller than the tuner
  tuner_scroll->setWidget(tuner_);
  tuner_scroll->setWidgetResizable(true);
  tuner_scroll->setFrameShape(QFrame::NoFrame);
  tuner_dock_->setWidget(tuner_scroll);
  addDockWidget(Qt::BottomDockWidgetArea, tuner_dock_);
  tabifyDockWidget(log_dock_, tuner_dock_);
  log_dock_->raise();
  resizeDocks({log_dock_}, {200}, Qt::Vertical);
  resizeDocks({link_dock_, charts_dock_}, {400, 420}, Qt::Horizontal);
}

void MainWindow::makeRoomForTuner() {
  // The tuner is for working in: the bottom area takes the whole width and half the height.
  setCorner(Qt::BottomLeftCorner, Qt::BottomDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::BottomDockWidgetArea);
  resizeDocks({tuner_dock_}, {height() / 2}, Qt::Vertical);
  // Before the window is shown (--panel tuner) the layout has no size yet: again once it has.
  QTimer::singleShot(0, this, [this] { resizeDocks({tuner_dock_}, {height() / 2}, Qt::Vertical); });
}

QDockWidget* MainWindow::addRightTab(const QString& title, const QString& name, QWidget* body) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(name);
  // Scrolls rather than forcing the window larger than a laptop screen: the panels' charts and
  // tables together are taller than the dock.
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(body);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  dock->setWidget(scroll);
  addDockWidget(Qt::RightDockWidgetArea, dock);
  tabifyDockWidget(charts_dock_, dock);
  return dock;
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* link = menuBar()->addMenu(tr("&Link"));
  QAction* connect_action =
      link->addAction(tr("&Connect..."), this, [this] { openConnectionDialog(); });
  connect_action->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_K));
  link->addAction(tr("&Disconnect"), this, &MainWindow::disconnectFromAgent);
  link->addSeparator();
  link->addAction(tr("Set &health rate..."), this, &MainWindow::askHealthRate);
  link->addAction(tr("Reset the &agent's link counters"), this, [this] {
    log(QStringLiteral("> command reset_link_stats requested"));
    worker_->sendCommand(protocol::CommandKind::reset_link_stats, {},
                         QStringLiteral("reset_link_stats"));
  });
  link->addAction(tr("Reset &our link counters"), this, [this] {
    worker_->resetStats();
    log(QStringLiteral("our link counters reset"));
  });

  QMenu* recording = menuBar()->addMenu(tr("&Recording"));
  record_action_ = recording->addAction(tr("&Record"));
  record_action_->setCheckable(true);
  record_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  connect(record_action_, &QAction::toggled, this,
          [this](bool on) { on ? startRecording() : stopRecording(); });
  recording->addAction(tr("Choose &folder..."), this, [this] {
    const QString folder =
        QFileDialog::getExistingDirectory(this, tr("Recording folder"), recordingFolder());
    if (folder.isEmpty()) return;
    open_settings()->setValue(kRecordFolderKey, folder);
    record_folder_.clear();
    log(tr("recording folder: %1").arg(folder));
    if (recording_->isRecording()) startRecording();  // a new file in the new folder
    updateRecordingStatus();
  });

  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(link_dock_->toggleViewAction());
  view->addAction(vehicle_dock_->toggleViewAction());
  view->addAction(charts_dock_->toggleViewAction());
  view->addAction(attitude_dock_->toggleViewAction());
  view->addAction(stereo_dock_->toggleViewAction());
  view->addAction(tracking_dock_->toggleViewAction());
  view->addAction(log_dock_->toggleViewAction());
  QAction* tuner_action = tuner_dock_->toggleViewAction();
  tuner_action->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_T));
  connect(tuner_action, &QAction::triggered, this, [this](bool on) {
    if (on) makeRoomForTuner();
  });
  view->addAction(tuner_action);
  view->addSeparator();
  view->addAction(tr("&Reset layout"), this, [this] { restoreState(default_state_); });

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About"), this, [this] {
    QMessageBox::about(this, tr("About Vireo ground station"),
                       tr("<b>Vireo ground station</b> %1<br>Operator console for the Vireo "
                          "vision system.")
                           .arg(QApplication::applicationVersion()));
  });
}

void MainWindow::restoreLayout() {
  auto settings = open_settings();
  const QByteArray geometry = settings->value(kGeometryKey).toByteArray();
  if (!geometry.isEmpty()) restoreGeometry(geometry);
  const QByteArray state = settings->value(kStateKey).toByteArray();
  if (!state.isEmpty()) restoreState(state);
}

void MainWindow::saveLayout() {
  auto settings = open_settings();
  settings->setValue(kGeometryKey, saveGeometry());
  settings->setValue(kStateKey, saveState());
  settings->sync();
}

void MainWindow::closeEvent(QCloseEvent* event) {
  saveLayout();
  QMainWindow::closeEvent(event);
}

void MainWindow::log(const QString& line) {
  event_log_->addLine(line);
}

void MainWindow::startup(const QString& agent, const QString& key_file) {
  auto settings = open_settings();
  ConnectionSettings remembered = load_connection(*settings);
  const bool given = !agent.isEmpty() || !key_file.isEmpty();
  const QString use_agent = agent.isEmpty() ? remembered.agent : agent;
  const QString use_key = key_file.isEmpty() ? remembered.key_file : key_file;
  if (use_agent.isEmpty() || use_key.isEmpty()) {
    openConnectionDialog();
    return;
  }
  const QString error = connectToAgent(use_agent, use_key);
  if (!error.isEmpty()) {
    openConnectionDialog((given ? tr("Cannot connect: ") : tr("The last connection failed: ")) +
                         error);
  }
  if (record_at_start_ && open_settings()->value(kRecordOnKey, true).toBool()) startRecording();
}

void MainWindow::setRecording(bool on, const QString& folder) {
  record_at_start_ = on;
  record_folder_ = folder;
}

QString MainWindow::recordingFolder() const {
  if (!record_folder_.isEmpty()) return record_folder_;
  const QString saved = open_settings()->value(kRecordFolderKey).toString();
  return saved.isEmpty() ? QString::fromStdString(recorder::default_log_dir().string()) : saved;
}

void MainWindow::startRecording() {
  const QString error = recording_->start(recordingFolder());
  if (error.isEmpty()) {
    log(tr("recording to %1").arg(recording_->file()));
    open_settings()->setValue(kRecordOnKey, true);
  } else {
    log(tr("cannot record: %1").arg(error));
  }
  updateRecordingStatus();
}

void MainWindow::stopRecording() {
  if (!recording_->isRecording()) return;
  recording_->stop();
  log(tr("recording stopped: %1").arg(recording_->file()));
  open_settings()->setValue(kRecordOnKey, false);
  updateRecordingStatus();
}

void MainWindow::updateRecordingStatus() {
  const bool on = recording_->isRecording();
  const recorder::RecorderStats s = recording_->stats();
  const bool failed = on && !s.error.empty();
  recording_label_->setText((on ? QStringLiteral("\u25CF ") : QString()) +
                            recording_->statusText());
  recording_label_->setStyleSheet(on && !failed
                                      ? QStringLiteral("color: #c0392b; font-weight: bold")
                                  : failed ? QStringLiteral("color: #d35400")
                                           : QStringLiteral("color: gray"));
  recording_label_->setToolTip(
      on ? tr("%1\n%2 messages, %3 dropped")
               .arg(recording_->file())
               .arg(s.written)
               .arg(s.dropped_full + s.dropped_failed + s.dropped_bad_time)
         : tr("Recording > Record starts a new file in %1").arg(recordingFolder()));
  if (record_action_) {
    const QSignalBlocker block(record_action_);
    record_action_->setChecked(on);
  }
  // The agent's black box beside ours: both are part of a pre-flight check.
  agent_log_label_->setVisible(agent_recording_.has_value());
  if (!agent_recording_) return;
  const protocol::RecordingStatus& a = *agent_recording_;
  agent_log_label_->setText(
      a.state == 1   ? tr("agent logging %1 MB").arg(static_cast<double>(a.bytes) / 1e6, 0, 'f', 1)
      : a.state == 2 ? tr("agent log STOPPED")
                     : tr("agent not logging"));
  agent_log_label_->setStyleSheet(a.state == 2 ? QStringLiteral("color: #d35400; font-weight: bold")
                                               : QStringLiteral("color: gray"));
  agent_log_label_->setToolTip(
      QString::fromStdString(a.file) +
      tr("\n%1 messages, %2 dropped").arg(a.messages).arg(a.dropped) +
      (a.error.empty() ? QString() : QStringLiteral("\n") + QString::fromStdString(a.error)));
}

QString MainWindow::connectToAgent(const QString& agent, const QString& key_file) {
  auto target = gslink::resolve_target(agent, key_file);
  if (!target) {
    log("cannot connect: " + target.error());
    return target.error();
  }
  connectToTarget(target.value());
  return {};
}

void MainWindow::connectToTarget(const gslink::LinkTarget& target) {
  auto settings = open_settings();
  save_connection(*settings, {target.agent_text, target.key_file});
  clearLiveData();
  link_panel_->showNotConnected();
  worker_->connectTo(target);
  recording_->operatorAction(QStringLiteral("connect to ") + target.agent_text);
  setWindowTitle(tr("Vireo ground station - agent %1").arg(target.agent_text));
  status_label_->setText(tr("agent %1").arg(target.agent_text));
}

void MainWindow::disconnectFromAgent() {
  recording_->operatorAction(QStringLiteral("disconnect"));
  worker_->disconnectFromAgent();
  link_panel_->showNotConnected();
  clearLiveData();
  setWindowTitle(tr("Vireo ground station"));
  status_label_->setText(tr("not connected"));
}

void MainWindow::openConnectionDialog(const QString& error) {
  if (dialog_) {
    dialog_->setError(error);
    dialog_->raise();
    dialog_->activateWindow();
    return;
  }
  auto settings = open_settings();
  const ConnectionSettings remembered = load_connection(*settings);
  dialog_ = new ConnectionDialog(remembered.agent, remembered.key_file, this);
  dialog_->setAttribute(Qt::WA_DeleteOnClose);
  dialog_->setError(error);
  connect(dialog_, &QDialog::accepted, this, [this] {
    if (dialog_ && dialog_->target()) connectToTarget(*dialog_->target());
  });
  connect(dialog_, &QObject::destroyed, this, [this] { dialog_ = nullptr; });
  dialog_->open();
}

void MainWindow::askHealthRate() {
  bool ok = false;
  // The agent decides what it accepts (1..50 Hz today); out-of-range values come back rejected.
  const double rate = QInputDialog::getDouble(this, tr("Set health rate"),
                                              tr("AgentHealth rate, Hz (the agent takes 1..50):"),
                                              last_health_rate_hz_, 0, 1000, 1, &ok);
  if (ok) requestHealthRate(rate);
}

void MainWindow::requestHealthRate(double rate_hz) {
  const QString description =
      QStringLiteral("set_health_rate %1 Hz").arg(QString::number(rate_hz, 'g', 4));
  log("> command " + description + " requested");
  protocol::SetHealthRate body;
  body.rate_hz = static_cast<float>(rate_hz);
  worker_->sendCommand(protocol::CommandKind::set_health_rate, protocol::encode_struct(body),
                       description);
}

void MainWindow::requestThumbnails(const protocol::SetThumbnails& s) {
  const QString description = QStringLiteral("set_thumbnails %1 %2 px q%3 %4 Hz")
                                  .arg(QString::fromStdString(s.camera))
                                  .arg(s.max_width)
                                  .arg(s.quality)
                                  .arg(QString::number(s.rate_hz, 'g', 4));
  log("> command " + description + " requested");
  worker_->sendCommand(protocol::CommandKind::set_thumbnails, protocol::encode_struct(s),
                       description);
}

void MainWindow::onHealth(const protocol::AgentHealth& h) {
  last_health_rate_hz_ = h.health_rate_hz;
  vehicle_view_->showHealth(h);
  link_panel_->showAgentHealth(h);
  live_->controls()->showAgentSettings(h.cameras, h.thumbnails);
  // Asked only once the agent lists the camera: before its source opens it has none and would
  // reject the request.
  if (watch_camera_.isEmpty() || watch_camera_asked_) return;
  const std::string want = watch_camera_.toStdString();
  if (h.thumbnails.camera == want) {
    watch_camera_asked_ = true;
    return;
  }
  for (const protocol::CameraDesc& c : h.cameras) {
    if (c.name != want) continue;
    watch_camera_asked_ = true;
    protocol::SetThumbnails s = h.thumbnails;
    s.camera = want;
    requestThumbnails(s);
  }
}

void MainWindow::watchCamera(const QString& camera) {
  watch_camera_ = camera;
  watch_camera_asked_ = false;
}

bool MainWindow::showPanel(const QString& name) {
  QDockWidget* dock = name == QLatin1String("charts")     ? charts_dock_
                      : name == QLatin1String("attitude") ? attitude_dock_
                      : name == QLatin1String("stereo")   ? stereo_dock_
                      : name == QLatin1String("tracking") ? tracking_dock_
                      : name == QLatin1String("tuner")    ? tuner_dock_
                                                          : nullptr;
  if (!dock) return false;
  dock->show();
  dock->raise();
  if (dock == tuner_dock_) makeRoomForTuner();
  return true;
}

void MainWindow::clearLiveData() {
  watch_camera_asked_ = false;
  vehicle_view_->clear();
  live_->view()->clear();
  charts_->clear();
  attitude_->clear();
  stereo_->clear();
  tracking_->clear();
}

void MainWindow::onSnapshot(const gslink::LinkSnapshot& s) {
  link_panel_->showSnapshot(s);
  const float rtt = s.agent.stats.counters.rtt_ms;
  status_label_->setText(
      tr("agent %1 | %2 | local UDP port %3 | RTT %4")
          .arg(s.agent_text, state_name(link_panel_->state()))
          .arg(s.local_port)
          .arg(rtt < 0 ? QStringLiteral("-") : QString::number(rtt, 'f', 1) + " ms"));
}

void MainWindow::onCommandReport(const gslink::CommandReport& report) {
  using Status = gslink::CommandReport::Status;
  // The tuner's fetches of what runs are queries it makes by itself: only a failed one is news.
  if (report.kind == protocol::CommandKind::get_controller &&
      (report.status == Status::sent || report.status == Status::applied)) {
    return;
  }
  last_report_ = report;
  // "> " for what we sent (or could not), "< " for what the agent answered.
  const bool outgoing = report.status == Status::sent || report.status == Status::not_sent;
  log((outgoing ? "> " : "< ") + gslink::describe(report));
}

}  // namespace vireo::gsapp
