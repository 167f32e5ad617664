/// @file
/// The points of one chart line over a rolling time window, kept apart from Qt Charts so they can
/// be appended at the message rate and handed to QXYSeries::replace() in one batch a few times a
/// second. Angles can be unwrapped so a heading that crosses +-180 deg draws without a jump.
#pragma once

#include <QList>
#include <QPointF>

#include <optional>
#include <utility>

namespace vireo::gscharts {

/// `wrapped_deg` moved by a whole number of turns to lie within 180 deg of `reference_deg`.
double unwrap_deg(double reference_deg, double wrapped_deg);

class RollingSeries {
 public:
  /// `unwrap_angle`: values are angles in degrees, unwrapped against the previous point.
  explicit RollingSeries(bool unwrap_angle = false) : unwrap_(unwrap_angle) {}

  /// Appends (t_s, value). Times are expected to increase; an older one is dropped (a late
  /// message would draw the line backwards). `first_reference` unwraps the first point of an
  /// angle series near another line of the same chart instead of in -180..180.
  void append(double t_s, double value, std::optional<double> first_reference = std::nullopt);
  /// Drops the points older than `t_min_s`.
  void trimBefore(double t_min_s);
  void clear();

  const QList<QPointF>& points() const { return points_; }
  bool empty() const { return points_.isEmpty(); }
  std::optional<double> lastValue() const;
  /// min and max of the values; nullopt when empty.
  std::optional<std::pair<double, double>> valueRange() const;
  /// Changed since the last markClean() (appended or trimmed).
  bool dirty() const { return dirty_; }
  void markClean() { dirty_ = false; }

 private:
  bool unwrap_;
  bool dirty_ = false;
  QList<QPointF> points_;
};

}  // namespace vireo::gscharts
