#include "charts/time_chart.h"

#include <QChart>
#include <QChartView>
#include <QGraphicsLayout>
#include <QLegend>
#include <QLineSeries>
#include <QPen>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace vireo::gscharts {

namespace {
/// The y axis's tick count before nice_range() rounds it.
constexpr int kYTicks = 5;
}  // namespace

SeriesStyle series_style(const QString& source) {
  if (source == QLatin1String("onboard")) return {QColor(31, 119, 180), Qt::SolidLine, 1.5};
  if (source == QLatin1String("truth")) return {QColor(20, 20, 20), Qt::DashLine, 1.5};
  // The vision estimates: red, so they stand out from the onboard blue in every panel.
  if (source == QLatin1String("vision") || source == QLatin1String("stereo")) {
    return {QColor(214, 39, 40), Qt::SolidLine, 1.5};
  }
  // Later estimators (vision attitude, stereo height, ...): a stable colour per name.
  static const QColor kPalette[] = {QColor(214, 39, 40), QColor(44, 160, 44), QColor(255, 127, 14),
                                    QColor(148, 103, 189), QColor(23, 190, 207)};
  const auto h = static_cast<std::size_t>(qHash(source));
  return {kPalette[h % std::size(kPalette)], Qt::SolidLine, 1.5};
}

NiceRange nice_range(double min, double max, int ticks) {
  // Qt Charts' AbstractDomain::looseNiceNumbers() and niceNumber(): steps of 1, 2 or 5 x 10^n.
  const auto nice_number = [](double x, bool ceiling) {
    const double z = std::pow(10.0, std::floor(std::log10(x)));
    const double q = x / z;
    double n;
    if (ceiling) {
      n = q <= 1.0 ? 1 : q <= 2.0 ? 2 : q <= 5.0 ? 5 : 10;
    } else {
      n = q < 1.5 ? 1 : q < 3.0 ? 2 : q < 7.0 ? 5 : 10;
    }
    return n * z;
  };
  const double range = nice_number(max - min, true);
  const double step = nice_number(range / (ticks - 1), false);
  const double lo = std::floor(min / step);
  const double hi = std::ceil(max / step);
  return {lo * step, hi * step, static_cast<int>(hi - lo) + 1};
}

QList<QPointF> decimate_to_columns(const QList<QPointF>& points, double t_start_s, double t_end_s,
                                   int columns) {
  if (columns <= 0 || points.size() <= 2 * columns || !(t_end_s > t_start_s)) return points;
  const double per_s = columns / (t_end_s - t_start_s);
  const auto column_of = [&](const QPointF& p) {
    return static_cast<long long>(std::floor((p.x() - t_start_s) * per_s));
  };
  QList<QPointF> out;
  out.reserve(2 * columns + 2);
  out.append(points.front());
  const qsizetype n = points.size();
  for (qsizetype i = 1; i < n - 1;) {
    const long long column = column_of(points[i]);
    qsizetype lo = i, hi = i, j = i + 1;
    for (; j < n - 1 && column_of(points[j]) == column; ++j) {
      if (points[j].y() < points[lo].y()) lo = j;
      if (points[j].y() > points[hi].y()) hi = j;
    }
    out.append(points[std::min(lo, hi)]);
    if (lo != hi) out.append(points[std::max(lo, hi)]);
    i = j;
  }
  if (n > 1) out.append(points.back());
  return out;
}

TimeChart::TimeChart(const QString& title, bool angle, double min_span, QWidget* parent)
    : angle_(angle), min_span_(min_span), chart_(new QChart()) {
  chart_->setTitle(title);
  QFont title_font = chart_->titleFont();
  title_font.setBold(true);
  chart_->setTitleFont(title_font);
  chart_->setMargins(QMargins(2, 2, 2, 2));
  chart_->layout()->setContentsMargins(0, 0, 0, 0);
  chart_->setBackgroundRoundness(0);
  chart_->legend()->setAlignment(Qt::AlignTop);
  chart_->setAnimationOptions(QChart::NoAnimation);
  axis_x_ = new QValueAxis(chart_);
  axis_x_->setLabelFormat(QStringLiteral("%.0f s"));
  // Ticks on whole 10 s of chart time, so the labels stay put while the window scrolls.
  axis_x_->setTickType(QValueAxis::TicksDynamic);
  axis_x_->setTickAnchor(0);
  axis_x_->setTickInterval(10);
  axis_y_ = new QValueAxis(chart_);
  axis_y_->setLabelFormat(QStringLiteral("%.4g"));
  axis_y_->setTickCount(kYTicks);
  chart_->addAxis(axis_x_, Qt::AlignBottom);
  chart_->addAxis(axis_y_, Qt::AlignLeft);
  axis_x_->setRange(-60, 0);
  axis_y_->setRange(-min_span_ / 2, min_span_ / 2);
  view_ = new QChartView(chart_, parent);  // takes ownership of the chart
  view_->setRenderHint(QPainter::Antialiasing);
  view_->setMinimumHeight(130);
}

TimeChart::~TimeChart() = default;

TimeChart::Line& TimeChart::line(const QString& source) {
  auto it = lines_.find(source);
  if (it != lines_.end()) return *it->second;
  auto l = std::make_unique<Line>();
  l->points = RollingSeries(angle_);
  l->series = new QLineSeries(chart_);
  l->series->setName(source);
  const SeriesStyle style = series_style(source);
  QPen pen(style.colour, style.width_px, style.pen);
  l->series->setPen(pen);
  chart_->addSeries(l->series);
  l->series->attachAxis(axis_x_);
  l->series->attachAxis(axis_y_);
  order_.push_back(source);
  return *lines_.emplace(source, std::move(l)).first->second;
}

void TimeChart::addPoint(const QString& source, double t_s, double value) {
  Line& l = line(source);
  std::optional<double> reference;
  if (angle_ && l.points.empty()) {
    // A new line starts on the same turn as the lines already drawn.
    for (const auto& [name, other] : lines_) {
      if (other.get() != &l && other->points.lastValue()) reference = other->points.lastValue();
    }
  }
  l.points.append(t_s, value, reference);
}

void TimeChart::recentreAngles() {
  // Unwrapping follows a vehicle that keeps turning to 540 deg and beyond; once every point
  // visible is a whole turn away, shift all lines back by that turn (values stay continuous).
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& [name, l] : lines_) {
    if (auto r = l->points.valueRange()) {
      lo = std::min(lo, r->first);
      hi = std::max(hi, r->second);
    }
  }
  if (!std::isfinite(lo)) return;
  double shift = 0;
  if (lo > 180) shift = -360 * std::floor((lo + 180) / 360);
  if (hi < -180) shift = 360 * std::floor((180 - hi) / 360);
  if (shift == 0) return;
  for (auto& [name, l] : lines_) {
    RollingSeries moved(true);
    for (const QPointF& p : l->points.points()) moved.append(p.x(), p.y() + shift);
    l->points = std::move(moved);
  }
}

void TimeChart::flush(double t_end_s, double window_s) {
  trim(t_end_s, window_s);
  present(t_end_s, window_s);
}

void TimeChart::trim(double t_end_s, double window_s) {
  const double t_start = t_end_s - window_s;
  for (auto& [name, l] : lines_) l->points.trimBefore(t_start);
  if (angle_) recentreAngles();
}

void TimeChart::present(double t_end_s, double window_s) {
  const double t_start = t_end_s - window_s;
  const int columns = view_->isVisible() ? static_cast<int>(chart_->plotArea().width()) : 0;
  double lo = INFINITY, hi = -INFINITY;
  for (auto& [name, l] : lines_) {
    if (auto r = l->points.valueRange()) {
      lo = std::min(lo, r->first);
      hi = std::max(hi, r->second);
    }
    if (!l->points.dirty()) continue;
    l->series->replace(columns > 0
                           ? decimate_to_columns(l->points.points(), t_start, t_end_s, columns)
                           : l->points.points());
    l->points.markClean();
  }
  // QValueAxis::setRange() is a no-op for an unchanged range; every real change re-lays out the
  // axis labels and re-maps every line, so each axis is set at most once per flush.
  axis_x_->setRange(t_start, t_end_s);
  if (!std::isfinite(lo)) return;
  const double mid = (lo + hi) / 2;
  const double span = std::max(min_span_, (hi - lo) * 1.15);
  // Round limits and ticks (5, 10, 25 rather than 14.2, 28.4), computed as
  // QValueAxis::applyNiceNumbers() does but applied once: the raw range then the nice one would
  // re-lay out the axis twice every flush even when the nice range stays the same.
  // From the same kYTicks every time, not the axis's current count (applyNiceNumbers() starts
  // from the count its last call left): the axis is a function of the points alone, so a chart
  // shown late gets the same axis as one shown all along.
  const NiceRange nice = nice_range(mid - span / 2, mid + span / 2, kYTicks);
  axis_y_->setRange(nice.min, nice.max);
  axis_y_->setTickCount(nice.ticks);
}

void TimeChart::clear() {
  for (auto& [name, l] : lines_) {
    l->points.clear();
    l->series->clear();
    l->points.markClean();
  }
}

const RollingSeries* TimeChart::series(const QString& source) const {
  auto it = lines_.find(source);
  return it == lines_.end() ? nullptr : &it->second->points;
}

QLineSeries* TimeChart::lineSeries(const QString& source) const {
  auto it = lines_.find(source);
  return it == lines_.end() ? nullptr : it->second->series;
}

std::vector<QString> TimeChart::sources() const {
  return order_;
}

}  // namespace vireo::gscharts
