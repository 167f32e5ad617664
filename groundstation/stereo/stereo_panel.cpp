#include "stereo/stereo_panel.h"

#include <QChartView>
#include <QShowEvent>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>

#include <algorithm>
#include <numbers>

namespace vireo::gsstereo {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
const QString kStereo = QStringLiteral("stereo");
const QString kOnboard = QStringLiteral("onboard");
const QString kTruth = QStringLiteral("truth");

std::optional<NedPose> ned_pose(const protocol::StateEstimate& e) {
  if (!e.valid) return std::nullopt;
  return NedPose{e.north_m, e.east_m, e.yaw_rad};
}

double seconds(std::int64_t ns) {
  return static_cast<double>(ns) / 1e9;
}
}  // namespace

StereoPanel::StereoPanel(QWidget* parent)
    : QWidget(parent), error_table_(new ErrorTable(this)), timer_(new QTimer(this)) {
  setObjectName(QStringLiteral("stereoPanel"));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  // "Start" is the first motion-valid stereo frame after connecting: the stereo odometry's x, y
  // and yaw are relative to its own first frame, the references to that moment.
  charts_[0] =
      std::make_unique<gscharts::TimeChart>(tr("Height above ground (m)"), false, 1.0, this);
  charts_[1] = std::make_unique<gscharts::TimeChart>(tr("x ahead of start (m)"), false, 1.0, this);
  charts_[2] = std::make_unique<gscharts::TimeChart>(tr("y right of start (m)"), false, 1.0, this);
  charts_[3] = std::make_unique<gscharts::TimeChart>(tr("Yaw since start (deg)"), true, 10.0, this);
  const QString tip = tr(
      "Start = the first motion-valid stereo frame after connecting. Onboard and truth x, y: their "
      "north/east displacement since then, rotated by their yaw at that moment into the level "
      "heading frame (x ahead, y right); yaw: their yaw minus its value then.");
  for (int i = 1; i < kPlots; ++i) charts_[static_cast<std::size_t>(i)]->view()->setToolTip(tip);
  charts_[0]->view()->setToolTip(
      tr("Stereo: the rig's distance to the fitted ground plane. Onboard and truth: altitude = "
         "-down (flat ground at down = 0)."));
  for (auto& c : charts_) layout->addWidget(c->view(), 1);
  layout->addWidget(error_table_, 0);
  connect(timer_, &QTimer::timeout, this, &StereoPanel::tick);
  timer_->start(kFlushMs);
}

StereoPanel::~StereoPanel() {
  // The chart views are children of this widget; destroy them (and their charts) while the
  // TimeCharts that point at them still exist.
  for (auto& c : charts_) delete c->view();
}

void StereoPanel::acceptStamp(std::int64_t stamp_ns) {
  if (clock_.restartsAt(stamp_ns)) clear();  // a new agent, a dataset replayed from its start
  clock_.accept(stamp_ns);
}

double StereoPanel::chartTime(std::int64_t stamp_ns) const {
  return clock_.seconds(stamp_ns);
}

std::optional<std::int64_t> StereoPanel::startStampNs() const {
  if (!started_) return std::nullopt;
  return start_ns_;
}

void StereoPanel::addVehicleState(const protocol::VehicleState& s) {
  if (!s.onboard.valid && !s.truth.valid) return;
  acceptStamp(s.stamp_ns);
  ++states_;
  const double t = chartTime(s.stamp_ns);
  if (s.onboard.valid) chart(Plot::height_m).addPoint(kOnboard, t, -s.onboard.down_m);
  if (s.truth.valid) chart(Plot::height_m).addPoint(kTruth, t, -s.truth.down_m);

  const StateRecord record{s.stamp_ns, ned_pose(s.onboard), ned_pose(s.truth)};
  if (!history_.empty() && record.stamp_ns < history_.back().stamp_ns) return;  // late: dropped
  history_.push_back(record);
  while (history_.size() > 1 && seconds(s.stamp_ns - history_.front().stamp_ns) > kStateHistoryS) {
    history_.pop_front();
  }
  if (started_) {
    plotReferences(record);
  } else {
    tryStart();  // plots this state too when it completes the start
  }
}

void StereoPanel::addEstimate(const protocol::StereoEstimate& e) {
  acceptStamp(e.stamp_ns);
  ++estimates_;
  const double t = chartTime(e.stamp_ns);
  const bool motion = e.valid && e.motion_valid;
  frames_.push_back({t, e.valid != 0, motion});
  latest_ = e;
  if (!e.valid) {
    last_invalid_reason_ = QString::fromStdString(e.reason);
    last_invalid_t_s_ = t;
    return;
  }
  chart(Plot::height_m).addPoint(kStereo, t, e.height_m);
  if (!motion) return;
  chart(Plot::x_m).addPoint(kStereo, t, e.x_m);
  chart(Plot::y_m).addPoint(kStereo, t, e.y_m);
  chart(Plot::yaw_deg).addPoint(kStereo, t, e.yaw_rad * kDegPerRad);
  if (!started_ && !pending_) {
    pending_ = PendingStart{e.stamp_ns, LevelPose{e.x_m, e.y_m, e.yaw_rad}};
    tryStart();
  }
}

void StereoPanel::tryStart() {
  if (!pending_) return;
  const std::int64_t t_ns = pending_->stamp_ns;
  // The states just before and just after the start frame.
  const auto after = std::find_if(history_.begin(), history_.end(),
                                  [&](const StateRecord& r) { return r.stamp_ns >= t_ns; });
  if (after == history_.begin() && (after == history_.end() || after->stamp_ns > t_ns)) {
    // No state at or before the frame (none yet, or the link came up after it): cannot
    // interpolate, so the next motion-valid frame is tried instead.
    pending_.reset();
    return;
  }
  if (after == history_.end()) return;  // wait for the next state
  const StateRecord& b = *after;
  const StateRecord& a = after == history_.begin() ? b : *std::prev(after);
  if (seconds(b.stamp_ns - a.stamp_ns) > kMaxStartGapS) {
    pending_.reset();  // a dropout around the frame
    return;
  }
  const double w = b.stamp_ns == a.stamp_ns ? 0.0
                                            : static_cast<double>(t_ns - a.stamp_ns) /
                                                  static_cast<double>(b.stamp_ns - a.stamp_ns);
  const auto start_of = [&](const std::optional<NedPose>& pa,
                            const std::optional<NedPose>& pb) -> std::optional<StartFrame> {
    if (!pa || !pb) return std::nullopt;
    return StartFrame{interpolate(*pa, *pb, w), pending_->stereo};
  };
  start_onboard_ = start_of(a.onboard, b.onboard);
  start_truth_ = start_of(a.truth, b.truth);
  started_ = true;
  start_ns_ = t_ns;
  pending_.reset();
  // The start point itself, then every state after it that already arrived.
  const double t0 = chartTime(t_ns);
  if (start_onboard_) plotReference(kOnboard, t0, *start_onboard_, start_onboard_->reference);
  if (start_truth_) plotReference(kTruth, t0, *start_truth_, start_truth_->reference);
  for (auto it = after; it != history_.end(); ++it) {
    if (it->stamp_ns > t_ns) plotReferences(*it);
  }
}

void StereoPanel::plotReferences(const StateRecord& state) {
  if (state.stamp_ns <= start_ns_) return;
  const double t = chartTime(state.stamp_ns);
  if (start_onboard_ && state.onboard) plotReference(kOnboard, t, *start_onboard_, *state.onboard);
  if (start_truth_ && state.truth) plotReference(kTruth, t, *start_truth_, *state.truth);
}

void StereoPanel::plotReference(const QString& source, double t_s, const StartFrame& start,
                                const NedPose& now) {
  const LevelPose p = reference_in_stereo_frame(start, now);
  chart(Plot::x_m).addPoint(source, t_s, p.x_m);
  chart(Plot::y_m).addPoint(source, t_s, p.y_m);
  chart(Plot::yaw_deg).addPoint(source, t_s, p.yaw_rad * kDegPerRad);
}

void StereoPanel::flush() {
  if (!clock_.started()) return;
  const double t_end = clock_.newestSeconds();
  for (auto& c : charts_) c->flush(t_end, window_s_);
  updateTable(t_end - window_s_);
  error_table_->setNumbers(table_);
}

void StereoPanel::tick() {
  if (isVisible()) {
    flush();
    return;
  }
  if (!clock_.started()) return;
  const double t_end = clock_.newestSeconds();
  for (auto& c : charts_) c->trim(t_end, window_s_);
  while (!frames_.empty() && frames_.front().t_s < t_end - window_s_) frames_.pop_front();
}

void StereoPanel::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  flush();
}

void StereoPanel::updateTable(double t_min_s) {
  while (!frames_.empty() && frames_.front().t_s < t_min_s) frames_.pop_front();
  StereoTable t;
  t.height_m = quantity_errors(chart(Plot::height_m), t_min_s, false);
  t.x_m = quantity_errors(chart(Plot::x_m), t_min_s, false);
  t.y_m = quantity_errors(chart(Plot::y_m), t_min_s, false);
  t.yaw_deg = quantity_errors(chart(Plot::yaw_deg), t_min_s, true);
  if (const gscharts::RollingSeries* h = chart(Plot::height_m).series(kStereo)) {
    double sum = 0;
    std::size_t n = 0;
    for (const QPointF& p : h->points()) {
      if (p.x() < t_min_s) continue;
      sum += p.y();
      ++n;
    }
    if (n > 0) t.mean_height_m = sum / static_cast<double>(n);
  }
  t.frames = frames_.size();
  for (const FrameRecord& f : frames_) {
    t.valid += f.valid ? 1 : 0;
    t.motion_valid += f.motion_valid ? 1 : 0;
  }
  if (latest_) {
    t.have_latest = true;
    t.latest_valid = latest_->valid != 0;
    t.latest_matches = latest_->matches;
    t.latest_inliers = latest_->inliers;
    t.latest_residual_m = latest_->residual_m;
  }
  t.last_invalid_reason = last_invalid_reason_;
  t.last_invalid_t_s = last_invalid_t_s_;
  table_ = t;
}

void StereoPanel::clear() {
  for (auto& c : charts_) c->clear();
  clock_.reset();
  estimates_ = states_ = 0;
  history_.clear();
  pending_.reset();
  started_ = false;
  start_ns_ = 0;
  start_onboard_.reset();
  start_truth_.reset();
  frames_.clear();
  latest_.reset();
  last_invalid_reason_.clear();
  last_invalid_t_s_.reset();
  table_ = StereoTable{};
  error_table_->setNumbers(table_);
}

}  // namespace vireo::gsstereo
