#include "tracking/tracking_panel.h"

#include <QChartView>
#include <QElapsedTimer>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QShowEvent>
#include <QTimer>
#include <QVBoxLayout>

#include "link/link_worker.h"
#include "live/thumbnail_view.h"
#include "tracking/metatypes.h"
#include "tracking/selection.h"
#include "tracking/tracking_commands.h"
#include "tracking/tracking_overlay.h"

namespace vireo::gstracking {

namespace {
// Line names; series_style() colours by name, and these pairs get different colours.
const QString kErrU = QStringLiteral("u_px");
const QString kErrV = QStringLiteral("v_px");
const QString kPanMove = QStringLiteral("pan_move");
const QString kTiltMove = QStringLiteral("tilt_move");
const QString kHeadingChange = QStringLiteral("heading_change");
const QString kPanCmd = QStringLiteral("pan");
const QString kTiltCmd = QStringLiteral("tilt");
}  // namespace

TrackingPanel::TrackingPanel(QWidget* parent)
    : QWidget(parent),
      timer_(new QTimer(this)),
      heading_pending_since_(std::make_unique<QElapsedTimer>()),
      ring_(std::make_shared<TrackingStateRing>()) {
  register_tracking_metatypes();
  setObjectName(QStringLiteral("trackingPanel"));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(4);

  status_text_ = tr("no tracking state yet");
  status_ = new QLabel(status_text_, this);
  status_->setObjectName(QStringLiteral("trackingStatus"));
  status_->setWordWrap(true);
  QFont bold = status_->font();
  bold.setBold(true);
  status_->setFont(bold);
  layout->addWidget(status_);

  selection_ = new QLabel(
      tr("drag a box on %1 to select a target").arg(QLatin1String(kTrackingCamera)), this);
  selection_->setObjectName(QStringLiteral("trackingSelection"));
  selection_->setWordWrap(true);
  layout->addWidget(selection_);

  auto* buttons = new QHBoxLayout();
  release_ = new QPushButton(tr("Release"), this);
  release_->setObjectName(QStringLiteral("trackingRelease"));
  release_->setToolTip(tr("Forget the template (right-click on the picture does the same)"));
  release_->setEnabled(false);  // the agent refuses a release without a template
  heading_ = new QPushButton(tr("Heading control"), this);
  heading_->setObjectName(QStringLiteral("trackingHeading"));
  heading_->setCheckable(true);
  heading_->setToolTip(tr("On: the heading controller turns the vehicle towards the target"));
  buttons->addWidget(release_);
  buttons->addWidget(heading_);
  buttons->addStretch(1);
  layout->addLayout(buttons);

  charts_[0] = std::make_unique<gscharts::TimeChart>(tr("Pixel error (px)"), false, 10.0, this);
  charts_[1] =
      std::make_unique<gscharts::TimeChart>(tr("Pan / tilt move (counts/frame)"), false, 2.0, this);
  charts_[2] = std::make_unique<gscharts::TimeChart>(tr("Heading change (rad)"), false, 0.1, this);
  charts_[3] =
      std::make_unique<gscharts::TimeChart>(tr("Servo command (0..255)"), false, 10.0, this);
  for (auto& c : charts_) layout->addWidget(c->view(), 1);

  connect(release_, &QPushButton::clicked, this, &TrackingPanel::releaseRequested);
  connect(heading_, &QPushButton::clicked, this, &TrackingPanel::onHeadingClicked);
  connect(timer_, &QTimer::timeout, this, &TrackingPanel::tick);
  timer_->start(kFlushMs);
}

TrackingPanel::~TrackingPanel() {
  // The chart views are children of this widget; destroy them (and their charts) while the
  // TimeCharts that point at them still exist.
  for (auto& c : charts_) delete c->view();
}

double TrackingPanel::chartTime(std::int64_t stamp_ns) const {
  return clock_.seconds(stamp_ns);
}

void TrackingPanel::addTrackingState(const protocol::TrackingState& s) {
  if (clock_.restartsAt(s.stamp_ns)) clear();  // the source started again
  clock_.accept(s.stamp_ns);
  ++received_;
  ring_->push(s);

  const auto state = static_cast<TrackerState>(s.state);
  status_text_ = QStringLiteral("%1 | %2 features | match %3")
                     .arg(tracker_state_name(s.state))
                     .arg(s.features)
                     .arg(s.match_score, 0, 'f', 2);
  if (!s.reason.empty()) status_text_ += QStringLiteral(" | ") + QString::fromStdString(s.reason);
  if (s.heading_engaged) status_text_ += QStringLiteral(" | heading engaged");
  status_state_ = s.state;
  if (isVisible()) showStatus();
  release_->setEnabled(state != TrackerState::idle);
  showHeading(s.heading_enabled != 0);

  const double t = chartTime(s.stamp_ns);
  // The error is the controller's input only when the tracker measured the target; otherwise the
  // agent sends 0, which is not a measurement and is left out.
  if (state == TrackerState::tracking) {
    chart(TrackingChart::pixel_error_px).addPoint(kErrU, t, s.err_u_px);
    chart(TrackingChart::pixel_error_px).addPoint(kErrV, t, s.err_v_px);
  }
  // Outputs are real while a template is held (0 = holding); idle has no controller at all.
  if (state != TrackerState::idle) {
    chart(TrackingChart::platform_cnt).addPoint(kPanMove, t, s.pan_move_cnt);
    chart(TrackingChart::platform_cnt).addPoint(kTiltMove, t, s.tilt_move_cnt);
    chart(TrackingChart::heading_rad).addPoint(kHeadingChange, t, s.heading_change_rad);
  }
  chart(TrackingChart::servo_cmd).addPoint(kPanCmd, t, s.pan_cmd);
  chart(TrackingChart::servo_cmd).addPoint(kTiltCmd, t, s.tilt_cmd);
}

void TrackingPanel::showHeading(bool enabled) {
  if (heading_pending_) {
    if (*heading_pending_ != enabled && heading_pending_since_->elapsed() < kHeadingPendingMs)
      return;  // the agent has not applied the operator's click yet
    heading_pending_.reset();
  }
  heading_->setChecked(enabled);
}

void TrackingPanel::onHeadingClicked(bool checked) {
  heading_pending_ = checked;
  heading_pending_since_->start();
  emit headingControlRequested(checked);
}

void TrackingPanel::showStatus() {
  status_->setText(status_text_);
  QPalette palette = status_->palette();
  palette.setColor(QPalette::WindowText,
                   !status_state_ || static_cast<TrackerState>(*status_state_) == TrackerState::idle
                       ? this->palette().color(QPalette::WindowText)
                       : tracker_state_colour(*status_state_).darker(130));
  status_->setPalette(palette);
}

void TrackingPanel::tick() {
  if (isVisible()) {
    flush();
    return;
  }
  if (!clock_.started()) return;
  const double t_end = clock_.newestSeconds();
  for (auto& c : charts_) c->trim(t_end, window_s_);
}

void TrackingPanel::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  showStatus();
  flush();
}

void TrackingPanel::flush() {
  if (!clock_.started()) return;
  const double t_end = clock_.newestSeconds();
  for (auto& c : charts_) c->flush(t_end, window_s_);
}

void TrackingPanel::clear() {
  for (auto& c : charts_) c->clear();
  ring_->clear();
  clock_.reset();
  received_ = 0;
  heading_pending_.reset();
  status_text_ = tr("no tracking state yet");
  status_state_.reset();
  status_->setText(status_text_);
  status_->setPalette(palette());
  release_->setEnabled(false);
}

void TrackingPanel::attachTo(gslive::ThumbnailView* view) {
  if (view->findChild<TemplateSelector*>(QString(), Qt::FindDirectChildrenOnly)) return;
  auto* selector = new TemplateSelector(view);
  selector_ = selector;
  view->addOverlay(std::make_unique<TrackingOverlay>(ring_, selector));
  connect(selector, &TemplateSelector::selected, this, &TrackingPanel::onSelected);
  connect(selector, &TemplateSelector::refused, this, &TrackingPanel::onRefused);
  connect(selector, &TemplateSelector::releaseRequested, this, &TrackingPanel::releaseRequested);
  // The tracked box follows the stream even between thumbnails (frames repaint it themselves).
  connect(timer_, &QTimer::timeout, view, &gslive::ThumbnailView::refresh);
}

void TrackingPanel::connectCommands(gslink::LinkWorker* worker) {
  const auto send = [worker](const TrackingCommand& c) {
    worker->sendCommand(c.kind, c.body, c.description);
  };
  connect(this, &TrackingPanel::selectRequested, worker,
          [send](const protocol::SelectTemplate& s) { send(select_command(s)); });
  connect(this, &TrackingPanel::releaseRequested, worker, [send] { send(release_command()); });
  connect(this, &TrackingPanel::headingControlRequested, worker,
          [send](bool on) { send(heading_command(on)); });
}

void TrackingPanel::onSelected(const protocol::SelectTemplate& s) {
  selection_->setText(tr("requested: %1,%2 %3x%4 px on %5 frame %6")
                          .arg(s.x_px)
                          .arg(s.y_px)
                          .arg(s.width_px)
                          .arg(s.height_px)
                          .arg(QString::fromStdString(s.camera))
                          .arg(s.frame_sequence));
  emit selectRequested(s);
}

void TrackingPanel::onRefused(const QString& reason) {
  selection_->setText(tr("not sent: %1").arg(reason));
}

QString TrackingPanel::statusText() const {
  return status_text_;
}

QString TrackingPanel::selectionText() const {
  return selection_->text();
}

}  // namespace vireo::gstracking
