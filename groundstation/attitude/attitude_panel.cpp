#include "attitude/attitude_panel.h"

#include <QChart>
#include <QChartView>
#include <QHeaderView>
#include <QLabel>
#include <QLineSeries>
#include <QShowEvent>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "attitude/skyline_overlay.h"

namespace vireo::gsattitude {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
const QString kVision = QString::fromLatin1(kVisionSource);
const QString kOnboard = QString::fromLatin1(kOnboardSource);
const QString kTruth = QString::fromLatin1(kTruthSource);

enum Column { rmse_onboard = 0, bias_onboard, rmse_truth, bias_truth, kColumns };

QString degrees(const std::optional<gscharts::ErrorStats>& s, bool bias) {
  if (!s) return QStringLiteral("-");
  return QString::number(bias ? s->bias : s->rmse, 'f', 2);
}

}  // namespace

AttitudePanel::AttitudePanel(QWidget* parent)
    : QWidget(parent),
      table_widget_(new QTableWidget(kAxes, kColumns, this)),
      validity_(new QLabel(this)),
      timer_(new QTimer(this)) {
  setObjectName(QStringLiteral("attitudePanel"));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  charts_[0] = std::make_unique<gscharts::TimeChart>(tr("Roll (deg)"), false, 2.0, this);
  charts_[1] = std::make_unique<gscharts::TimeChart>(tr("Pitch (deg)"), false, 2.0, this);
  charts_[2] = std::make_unique<gscharts::TimeChart>(tr("Yaw (deg)"), true, 10.0, this);
  charts_[2]->view()->setToolTip(
      tr("Vision yaw is relative to the compass's first frame; it is drawn moved by the onboard "
         "yaw minus the vision yaw at its first sample, so both lines start together."));
  for (auto& c : charts_) layout->addWidget(c->view(), 1);

  table_widget_->setObjectName(QStringLiteral("attitudeErrors"));
  table_widget_->setHorizontalHeaderLabels(
      {tr("RMSE\nvs onboard"), tr("bias\nvs onboard"), tr("RMSE\nvs truth"), tr("bias\nvs truth")});
  table_widget_->setVerticalHeaderLabels({tr("roll (deg)"), tr("pitch (deg)"), tr("yaw (deg)")});
  table_widget_->setToolTip(
      tr("Vision against the onboard IMU/EKF and the truth over the visible window: bias = mean "
         "of (vision - reference), RMSE = its root mean square; the reference is interpolated at "
         "each vision frame. Yaw: vision offset to onboard at its first sample."));
  table_widget_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_widget_->setSelectionMode(QAbstractItemView::NoSelection);
  table_widget_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_widget_->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_widget_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  table_widget_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  for (int r = 0; r < kAxes; ++r) {
    for (int c = 0; c < kColumns; ++c) {
      auto* item = new QTableWidgetItem(QStringLiteral("-"));
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_widget_->setItem(r, c, item);
    }
  }
  table_widget_->resizeRowsToContents();
  int height =
      table_widget_->horizontalHeader()->sizeHint().height() + 2 * table_widget_->frameWidth();
  for (int r = 0; r < kAxes; ++r) height += table_widget_->rowHeight(r);
  table_widget_->setFixedHeight(height);
  layout->addWidget(table_widget_);
  validity_->setObjectName(QStringLiteral("attitudeValidity"));
  validity_->setWordWrap(true);
  layout->addWidget(validity_);
  showTable();

  connect(timer_, &QTimer::timeout, this, &AttitudePanel::tick);
  timer_->start(kFlushMs);
}

AttitudePanel::~AttitudePanel() {
  // The chart views are children of this widget; destroy them (and their charts) while the
  // TimeCharts that point at them still exist.
  for (auto& c : charts_) delete c->view();
}

void AttitudePanel::acceptStamp(std::int64_t stamp_ns) {
  if (clock_.restartsAt(stamp_ns)) clear();  // a new compass zero, a new time origin
  clock_.accept(stamp_ns);
}

double AttitudePanel::chartTime(std::int64_t stamp_ns) const {
  return clock_.seconds(stamp_ns);
}

void AttitudePanel::addVehicleState(const protocol::VehicleState& s) {
  if (!s.onboard.valid && !s.truth.valid) return;
  acceptStamp(s.stamp_ns);
  ++states_received_;
  const double t = chartTime(s.stamp_ns);
  const auto add = [&](const QString& source, const protocol::StateEstimate& e) {
    if (!e.valid) return;
    chart(Axis::roll).addPoint(source, t, e.roll_rad * kDegPerRad);
    chart(Axis::pitch).addPoint(source, t, e.pitch_rad * kDegPerRad);
    chart(Axis::yaw).addPoint(source, t, e.yaw_rad * kDegPerRad);
  };
  add(kOnboard, s.onboard);
  add(kTruth, s.truth);
  if (!pending_yaw_.empty()) placePendingYaw();
}

void AttitudePanel::addEstimate(const protocol::AttitudeEstimate& e) {
  acceptStamp(e.stamp_ns);
  ring_->add(e);
  ++estimates_received_;
  const double t = chartTime(e.stamp_ns);
  marks_.push_back({t, e.valid != 0, e.yaw_valid != 0});
  table_.last_frame_valid = e.valid && e.yaw_valid;
  if (!table_.last_frame_valid && !e.reason.empty()) {
    table_.last_reason = QString::fromStdString(e.reason);
    table_.last_reason_t_s = t;
  }
  if (e.valid) {
    chart(Axis::roll).addPoint(kVision, t, e.roll_rad * kDegPerRad);
    chart(Axis::pitch).addPoint(kVision, t, e.pitch_rad * kDegPerRad);
  }
  if (e.yaw_valid) {
    pending_yaw_.push_back(QPointF(t, e.yaw_rad * kDegPerRad));
    placePendingYaw();
  }
}

void AttitudePanel::placePendingYaw() {
  if (pending_yaw_.empty()) return;
  if (!yaw_offset_deg_) {
    // The first vision yaw with onboard yaw around it fixes the offset; earlier ones (before
    // the first state after connecting) wait and are drawn with the same offset.
    const gscharts::RollingSeries* onboard = chart(Axis::yaw).series(kOnboard);
    for (const QPointF& p : pending_yaw_) {
      if (!onboard || onboard->empty() || onboard->points().back().x() < p.x()) break;
      if (const auto ref = value_at(*onboard, p.x(), kMaxGapS)) {
        if (const gscharts::RollingSeries* truth = chart(Axis::yaw).series(kTruth)) {
          if (const auto t = value_at(*truth, p.x(), kMaxGapS)) {
            truth_anchor_deg_ = std::remainder(*t - *ref, 360.0);
          }
        }
        setYawOffset(*ref - p.y(), true);
        break;
      }
    }
    if (!yaw_offset_deg_) {
      if (clock_.newestSeconds() - pending_yaw_.front().x() <= kYawOffsetWaitS) return;
      setYawOffset(0, false);  // no onboard yaw to compare with: drawn as the compass gives it
    }
  }
  for (const QPointF& p : pending_yaw_)
    chart(Axis::yaw).addPoint(kVision, p.x(), p.y() + *yaw_offset_deg_);
  pending_yaw_.clear();
}

void AttitudePanel::setYawOffset(double offset_deg, bool from_onboard) {
  yaw_offset_deg_ = offset_deg;
  const QString title = from_onboard
                            ? tr("Yaw (deg), vision %1%2 deg (onboard at its first sample)")
                                  .arg(offset_deg < 0 ? QStringLiteral("-") : QStringLiteral("+"))
                                  .arg(std::abs(offset_deg), 0, 'f', 1)
                            : tr("Yaw (deg), vision relative to its first frame (no onboard yaw)");
  chart(Axis::yaw).view()->chart()->setTitle(title);
}

void AttitudePanel::flush() {
  if (!clock_.started()) return;
  placePendingYaw();
  const double t_end = clock_.newestSeconds();
  const double t_min = t_end - window_s_;
  for (auto& c : charts_) c->flush(t_end, window_s_);
  while (!marks_.empty() && marks_.front().t_s < t_min) marks_.pop_front();
  for (int a = 0; a < kAxes; ++a) {
    const gscharts::TimeChart& c = *charts_[a];
    table_.axes[a] = axis_errors(c.series(kVision), c.series(kOnboard), c.series(kTruth), t_min,
                                 kMaxGapS, a == static_cast<int>(Axis::yaw));
  }
  const gscharts::TimeChart& yaw = chart(Axis::yaw);
  if (truth_anchor_deg_ && yaw.series(kVision) && yaw.series(kTruth)) {
    gscharts::RollingSeries anchored(true);
    for (const QPointF& p : yaw.series(kVision)->points()) {
      anchored.append(p.x(), p.y() + *truth_anchor_deg_);
    }
    table_.axes[static_cast<int>(Axis::yaw)].vs_truth =
        gscharts::error_stats(anchored, *yaw.series(kTruth), t_min, kMaxGapS, true);
  }
  count_frames(marks_, t_min, table_);
  showTable();
}

void AttitudePanel::tick() {
  if (isVisible()) {
    flush();
    return;
  }
  if (!clock_.started()) return;
  placePendingYaw();
  const double t_end = clock_.newestSeconds();
  for (auto& c : charts_) c->trim(t_end, window_s_);
  while (!marks_.empty() && marks_.front().t_s < t_end - window_s_) marks_.pop_front();
}

void AttitudePanel::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  flush();
}

void AttitudePanel::showTable() {
  for (int a = 0; a < kAxes; ++a) {
    const AxisErrors& e = table_.axes[a];
    table_widget_->item(a, rmse_onboard)->setText(degrees(e.vs_onboard, false));
    table_widget_->item(a, bias_onboard)->setText(degrees(e.vs_onboard, true));
    table_widget_->item(a, rmse_truth)->setText(degrees(e.vs_truth, false));
    table_widget_->item(a, bias_truth)->setText(degrees(e.vs_truth, true));
  }
  QString text;
  if (table_.frames == 0) {
    text = tr("no vision frames in the window");
  } else {
    text = tr("valid %1 % (yaw %2 %) of %3 frames")
               .arg(table_.validPercent(), 0, 'f', 1)
               .arg(table_.yawValidPercent(), 0, 'f', 1)
               .arg(table_.frames);
  }
  if (!table_.last_reason.isEmpty()) {
    text += tr("; last refused at %1 s: %2")
                .arg(table_.last_reason_t_s, 0, 'f', 1)
                .arg(table_.last_reason);
  }
  validity_->setText(text);
  const QString sheet =
      table_.last_frame_valid ? QString() : QStringLiteral("color: rgb(200, 30, 30)");
  // setStyleSheet() repolishes even for the same sheet.
  if (validity_->styleSheet() != sheet) validity_->setStyleSheet(sheet);
}

void AttitudePanel::clear() {
  for (auto& c : charts_) c->clear();
  chart(Axis::yaw).view()->chart()->setTitle(tr("Yaw (deg)"));
  ring_->clear();
  marks_.clear();
  pending_yaw_.clear();
  yaw_offset_deg_.reset();
  truth_anchor_deg_.reset();
  table_ = {};
  clock_.reset();
  estimates_received_ = states_received_ = 0;
  showTable();
}

std::unique_ptr<gslive::FrameOverlay> AttitudePanel::makeSkylineOverlay() const {
  return std::make_unique<SkylineOverlay>(ring_);
}

}  // namespace vireo::gsattitude
