#include "charts/charts_view.h"

#include <QChartView>
#include <QShowEvent>
#include <QTimer>
#include <QVBoxLayout>

#include <numbers>

namespace vireo::gscharts {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
const QString kOnboard = QStringLiteral("onboard");
const QString kTruth = QStringLiteral("truth");
}  // namespace

ChartsView::ChartsView(QWidget* parent) : QWidget(parent), timer_(new QTimer(this)) {
  setObjectName(QStringLiteral("chartsView"));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  charts_[0] = std::make_unique<TimeChart>(tr("Roll (deg)"), false, 2.0, this);
  charts_[1] = std::make_unique<TimeChart>(tr("Pitch (deg)"), false, 2.0, this);
  charts_[2] = std::make_unique<TimeChart>(tr("Yaw (deg)"), true, 10.0, this);
  charts_[3] = std::make_unique<TimeChart>(tr("Altitude (m)"), false, 1.0, this);
  for (auto& c : charts_) layout->addWidget(c->view(), 1);
  connect(timer_, &QTimer::timeout, this, &ChartsView::tick);
  timer_->start(kFlushMs);
}

ChartsView::~ChartsView() {
  // The chart views are children of this widget; destroy them (and their charts) while the
  // TimeCharts that point at them still exist.
  for (auto& c : charts_) delete c->view();
}

bool ChartsView::acceptStamp(std::int64_t stamp_ns) {
  if (clock_.restartsAt(stamp_ns)) clear();  // a new agent, a dataset replayed from its start
  clock_.accept(stamp_ns);
  return true;
}

double ChartsView::chartTime(std::int64_t stamp_ns) const {
  return clock_.seconds(stamp_ns);
}

void ChartsView::addVehicleState(const protocol::VehicleState& s) {
  if (!s.onboard.valid && !s.truth.valid) return;
  acceptStamp(s.stamp_ns);
  ++states_;
  const double t = chartTime(s.stamp_ns);
  const auto add = [&](const QString& source, const protocol::StateEstimate& e) {
    if (!e.valid) return;
    chart(Quantity::roll_deg).addPoint(source, t, e.roll_rad * kDegPerRad);
    chart(Quantity::pitch_deg).addPoint(source, t, e.pitch_rad * kDegPerRad);
    chart(Quantity::yaw_deg).addPoint(source, t, e.yaw_rad * kDegPerRad);
    chart(Quantity::altitude_m).addPoint(source, t, -e.down_m);
  };
  add(kOnboard, s.onboard);
  add(kTruth, s.truth);
}

void ChartsView::addSample(Quantity quantity, const QString& source, std::int64_t stamp_ns,
                           double value) {
  acceptStamp(stamp_ns);
  chart(quantity).addPoint(source, chartTime(stamp_ns), value);
}

void ChartsView::flush() {
  if (!clock_.started()) return;
  const double t_end = clock_.newestSeconds();
  for (auto& c : charts_) c->flush(t_end, window_s_);
}

void ChartsView::tick() {
  if (isVisible()) {
    flush();
    return;
  }
  if (!clock_.started()) return;
  const double t_end = clock_.newestSeconds();
  for (auto& c : charts_) c->trim(t_end, window_s_);
}

void ChartsView::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  flush();
}

void ChartsView::clear() {
  for (auto& c : charts_) c->clear();
  clock_.reset();
  states_ = 0;
}

}  // namespace vireo::gscharts
