#include "score/score.h"

#include <algorithm>
#include <cmath>

#include "geometry/frames.h"
#include "score/table.h"

namespace vireo::score {
namespace {

using geometry::deg;

// The state at `t` (linear position, slerp attitude), or nullopt outside the span.
std::optional<sensor::StateSample> state_at(const std::vector<sensor::StateSample>& s,
                                            std::int64_t t) {
  if (s.empty() || t < s.front().stamp_ns || t > s.back().stamp_ns) return std::nullopt;
  auto hi =
      std::lower_bound(s.begin(), s.end(), t,
                       [](const sensor::StateSample& a, std::int64_t v) { return a.stamp_ns < v; });
  if (hi->stamp_ns == t || hi == s.begin()) return *hi;
  const auto lo = hi - 1;
  const double w =
      static_cast<double>(t - lo->stamp_ns) / static_cast<double>(hi->stamp_ns - lo->stamp_ns);
  sensor::StateSample out = *lo;
  out.stamp_ns = t;
  out.world_p_m = (1 - w) * lo->world_p_m + w * hi->world_p_m;
  out.world_v_mps = (1 - w) * lo->world_v_mps + w * hi->world_v_mps;
  out.world_q_body = lo->world_q_body.slerp(w, hi->world_q_body);
  return out;
}

geometry::EulerZyx euler(const sensor::StateSample& s) {
  return geometry::euler_from_rotation(s.world_q_body.toRotationMatrix());
}

class Accumulator {
 public:
  void add(double e) {
    ++n_;
    sum_ += e;
    sum2_ += e * e;
    max_ = std::max(max_, std::abs(e));
  }
  Stats stats() const {
    Stats s;
    s.n = n_;
    if (n_ == 0) return s;
    s.mean = sum_ / n_;
    s.rmse = std::sqrt(sum2_ / n_);
    s.max_abs = max_;
    return s;
  }

 private:
  int n_ = 0;
  double sum_ = 0, sum2_ = 0, max_ = 0;
};

}  // namespace

base::Result<std::vector<AttitudeRow>, std::string> read_attitude_csv(const std::string& path) {
  auto t = read_table(path, {"timestamp_ns", "roll_rad", "pitch_rad", "yaw_rad", "valid"});
  if (!t) return t.error();
  const Columns c(*t);
  const bool split = c.has("roll_pitch_valid");
  std::vector<AttitudeRow> out;
  for (std::size_t r = 0; r < t->rows.size(); ++r) {
    AttitudeRow row;
    auto stamp = c.stamp_ns(r, "timestamp_ns");
    if (!stamp) return stamp.error();
    row.stamp_ns = *stamp;
    double v[5];
    const char* names[] = {"timestamp_ns", "roll_rad", "pitch_rad", "yaw_rad", "valid"};
    for (int k = 1; k < 5; ++k) {
      auto x = c.number(r, names[k]);
      if (!x) return x.error();
      v[k] = *x;
    }
    row.roll_rad = v[1];
    row.pitch_rad = v[2];
    row.yaw_rad = v[3];
    row.roll_pitch_valid = row.yaw_valid = v[4] == 1;
    if (split) {
      auto rp = c.number(r, "roll_pitch_valid");
      auto y = c.number(r, "yaw_valid");
      if (!rp) return rp.error();
      if (!y) return y.error();
      row.roll_pitch_valid = *rp == 1;
      row.yaw_valid = *y == 1;
    }
    out.push_back(row);
  }
  return out;
}

base::Result<std::vector<StereoRow>, std::string> read_stereo_csv(const std::string& path) {
  auto t = read_table(path, {"timestamp_ns", "height_m", "x_m", "y_m", "yaw_rad", "valid"});
  if (!t) return t.error();
  const Columns c(*t);
  std::vector<StereoRow> out;
  for (std::size_t r = 0; r < t->rows.size(); ++r) {
    StereoRow row;
    auto stamp = c.stamp_ns(r, "timestamp_ns");
    if (!stamp) return stamp.error();
    row.stamp_ns = *stamp;
    double v[6];
    const char* names[] = {"timestamp_ns", "height_m", "x_m", "y_m", "yaw_rad", "valid"};
    for (int k = 1; k < 6; ++k) {
      auto x = c.number(r, names[k]);
      if (!x) return x.error();
      v[k] = *x;
    }
    row.height_m = v[1];
    row.x_m = v[2];
    row.y_m = v[3];
    row.yaw_rad = v[4];
    row.motion_valid = v[5] == 1;
    row.height_valid = std::isfinite(row.height_m);
    out.push_back(row);
  }
  return out;
}

AttitudeScore score_attitude(const std::vector<AttitudeRow>& rows,
                             const std::vector<sensor::StateSample>& states) {
  AttitudeScore s;
  Accumulator roll, pitch, yaw;
  std::optional<double> yaw0_ref, yaw0_est;
  double ref_yaw_unwrapped = 0;
  std::optional<double> last_ref_yaw;
  for (const AttitudeRow& r : rows) {
    const auto st = state_at(states, r.stamp_ns);
    if (!st) continue;
    ++s.rows;
    const geometry::EulerZyx e = euler(*st);
    // The reference yaw, unwrapped along the flight.
    ref_yaw_unwrapped =
        last_ref_yaw ? geometry::unwrap_near(e.yaw_rad, ref_yaw_unwrapped) : e.yaw_rad;
    last_ref_yaw = e.yaw_rad;
    if (r.roll_pitch_valid) {
      ++s.valid_roll_pitch;
      roll.add(deg(geometry::wrap_pi(r.roll_rad - e.roll_rad)));
      pitch.add(deg(r.pitch_rad - e.pitch_rad));
    }
    if (r.yaw_valid) {
      ++s.valid_yaw;
      if (!yaw0_ref) {
        yaw0_ref = ref_yaw_unwrapped;
        yaw0_est = r.yaw_rad;
      }
      yaw.add(deg((r.yaw_rad - *yaw0_est) - (ref_yaw_unwrapped - *yaw0_ref)));
    }
  }
  s.roll_deg = roll.stats();
  s.pitch_deg = pitch.stats();
  s.yaw_deg = yaw.stats();
  return s;
}

StereoScore score_stereo(const std::vector<StereoRow>& rows,
                         const std::vector<sensor::StateSample>& states) {
  StereoScore s;
  Accumulator height, x, y, yaw;
  std::optional<sensor::StateSample> first, previous;
  double first_yaw = 0, ref_yaw_unwrapped = 0, height_sum = 0;
  std::optional<std::pair<double, double>> last_error;
  for (const StereoRow& r : rows) {
    const auto st = state_at(states, r.stamp_ns);
    if (!st) continue;
    ++s.rows;
    const geometry::EulerZyx e = euler(*st);
    ref_yaw_unwrapped = previous ? geometry::unwrap_near(e.yaw_rad, ref_yaw_unwrapped) : e.yaw_rad;
    if (r.height_valid) {
      ++s.valid_height;
      const double ref_h = -st->world_p_m.z();
      height.add(r.height_m - ref_h);
      height_sum += ref_h;
    }
    if (r.motion_valid) {
      ++s.valid_motion;
      if (!first) {
        first = *st;
        first_yaw = ref_yaw_unwrapped;
      }
      // The reference displacement in the first state's level heading frame (x ahead, y right).
      const geometry::Vec3 d = st->world_p_m - first->world_p_m;
      const double c = std::cos(first_yaw), sn = std::sin(first_yaw);
      const double ref_x = c * d.x() + sn * d.y();
      const double ref_y = -sn * d.x() + c * d.y();
      x.add(r.x_m - ref_x);
      y.add(r.y_m - ref_y);
      yaw.add(deg(r.yaw_rad - (ref_yaw_unwrapped - first_yaw)));
      last_error = std::make_pair(r.x_m - ref_x, r.y_m - ref_y);
    }
    if (previous && first) {
      const geometry::Vec3 step = st->world_p_m - previous->world_p_m;
      s.distance_flown_m += std::hypot(step.x(), step.y());
    }
    previous = *st;
  }
  s.height_m = height.stats();
  s.mean_height_m = s.valid_height ? height_sum / s.valid_height : 0;
  s.x_m = x.stats();
  s.y_m = y.stats();
  s.yaw_deg = yaw.stats();
  if (last_error) s.end_drift_m = std::hypot(last_error->first, last_error->second);
  return s;
}

}  // namespace vireo::score
