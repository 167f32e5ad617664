#include "attitude/attitude_table.h"

#include <algorithm>

namespace vireo::gsattitude {

std::optional<double> value_at(const gscharts::RollingSeries& series, double t_s,
                               double max_gap_s) {
  const QList<QPointF>& p = series.points();
  if (p.isEmpty() || t_s < p.front().x() || t_s > p.back().x()) return std::nullopt;
  const auto after = std::lower_bound(p.begin(), p.end(), t_s,
                                      [](const QPointF& q, double t) { return q.x() < t; });
  if (after->x() == t_s) return after->y();
  const QPointF& b = *after;
  const QPointF& a = *std::prev(after);  // exists: t_s > front().x() here
  const double span = b.x() - a.x();
  if (span > max_gap_s) return std::nullopt;
  return a.y() + (t_s - a.x()) / span * (b.y() - a.y());
}

AxisErrors axis_errors(const gscharts::RollingSeries* vision,
                       const gscharts::RollingSeries* onboard, const gscharts::RollingSeries* truth,
                       double t_min_s, double max_gap_s, bool angle) {
  AxisErrors out;
  if (!vision) return out;
  if (onboard) out.vs_onboard = gscharts::error_stats(*vision, *onboard, t_min_s, max_gap_s, angle);
  if (truth) out.vs_truth = gscharts::error_stats(*vision, *truth, t_min_s, max_gap_s, angle);
  return out;
}

void count_frames(const std::deque<FrameMark>& marks, double t_min_s, AttitudeTable& table) {
  table.frames = table.valid_frames = table.yaw_valid_frames = 0;
  for (const FrameMark& m : marks) {
    if (m.t_s < t_min_s) continue;
    ++table.frames;
    table.valid_frames += m.valid ? 1 : 0;
    table.yaw_valid_frames += m.yaw_valid ? 1 : 0;
  }
}

}  // namespace vireo::gsattitude
