#include "charts/error_stats.h"

#include <algorithm>
#include <cmath>

namespace vireo::gscharts {

std::optional<ErrorStats> error_stats(const RollingSeries& estimate, const RollingSeries& reference,
                                      double t_min_s, double max_gap_s, bool angle) {
  const QList<QPointF>& ref = reference.points();
  if (ref.size() < 2) return std::nullopt;
  ErrorStats s;
  double sum = 0, sum_sq = 0;
  qsizetype j = 0;  // ref[j].x() <= t < ref[j + 1].x(), advanced monotonically
  for (const QPointF& p : estimate.points()) {
    const double t = p.x();
    if (t < t_min_s || t < ref.front().x() || t > ref.back().x()) continue;
    while (j + 2 < ref.size() && ref[j + 1].x() <= t) ++j;
    const QPointF& a = ref[j];
    const QPointF& b = ref[j + 1];
    const double span = b.x() - a.x();
    if (span > max_gap_s) continue;
    const double w = span > 0 ? (t - a.x()) / span : 0;
    double e = p.y() - (a.y() + w * (b.y() - a.y()));
    // Two independently unwrapped lines may sit whole turns apart.
    if (angle) e = std::remainder(e, 360.0);
    ++s.samples;
    sum += e;
    sum_sq += e * e;
    s.max_abs = std::max(s.max_abs, std::abs(e));
  }
  if (s.samples == 0) return std::nullopt;
  const double n = static_cast<double>(s.samples);
  s.bias = sum / n;
  s.mse = sum_sq / n;
  s.rmse = std::sqrt(s.mse);
  return s;
}

}  // namespace vireo::gscharts
