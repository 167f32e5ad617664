#include "charts/rolling_series.h"

#include <algorithm>
#include <cmath>

namespace vireo::gscharts {

double unwrap_deg(double reference_deg, double wrapped_deg) {
  return wrapped_deg + 360.0 * std::round((reference_deg - wrapped_deg) / 360.0);
}

void RollingSeries::append(double t_s, double value, std::optional<double> first_reference) {
  if (!std::isfinite(t_s) || !std::isfinite(value)) return;
  if (!points_.isEmpty() && t_s < points_.back().x()) return;
  if (unwrap_) {
    if (!points_.isEmpty()) {
      value = unwrap_deg(points_.back().y(), value);
    } else if (first_reference) {
      value = unwrap_deg(*first_reference, value);
    }
  }
  points_.append(QPointF(t_s, value));
  dirty_ = true;
}

void RollingSeries::trimBefore(double t_min_s) {
  const auto first_kept = std::lower_bound(points_.begin(), points_.end(), t_min_s,
                                           [](const QPointF& p, double t) { return p.x() < t; });
  const auto n = first_kept - points_.begin();
  if (n == 0) return;
  points_.remove(0, n);
  dirty_ = true;
}

void RollingSeries::clear() {
  if (points_.isEmpty()) return;
  points_.clear();
  dirty_ = true;
}

std::optional<double> RollingSeries::lastValue() const {
  if (points_.isEmpty()) return std::nullopt;
  return points_.back().y();
}

std::optional<std::pair<double, double>> RollingSeries::valueRange() const {
  if (points_.isEmpty()) return std::nullopt;
  const auto [lo, hi] =
      std::minmax_element(points_.begin(), points_.end(),
                          [](const QPointF& a, const QPointF& b) { return a.y() < b.y(); });
  return std::make_pair(lo->y(), hi->y());
}

}  // namespace vireo::gscharts
