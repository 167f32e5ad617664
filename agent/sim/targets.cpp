#include "sim/targets.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace vireo::sim {

using geometry::Vec3;

namespace {

// Densely sampled polyline through the points with each inner corner replaced by a circular arc
// of radius `r` (smaller where the sides are short), so the heading turns continuously.
std::vector<Vec3> filleted(const std::vector<Vec3>& pts, bool closed, double r) {
  const int n = static_cast<int>(pts.size());
  const auto at = [&](int i) { return pts[((i % n) + n) % n]; };
  struct Corner {
    Vec3 in, out, centre;
    double a0 = 0, sweep = 0, radius = 0;
    bool round = false;
  };
  std::vector<Corner> corners(n);
  for (int i = 0; i < n; ++i) {
    Corner& c = corners[i];
    c.in = c.out = at(i);
    if (!closed && (i == 0 || i == n - 1)) continue;
    const Vec3 a = at(i - 1), b = at(i), d = at(i + 1);
    const Vec3 u = (b - a).normalized(), v = (d - b).normalized();
    const double turn = std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
    if (std::abs(turn) < 1e-6) continue;
    const double half_side = 0.5 * std::min((b - a).norm(), (d - b).norm());
    const double t = std::min(r * std::tan(std::abs(turn) / 2), half_side);
    c.radius = t / std::tan(std::abs(turn) / 2);
    c.in = b - t * u;
    c.out = b + t * v;
    const Vec3 left(-u.y(), u.x(), 0);  // to the left of travel in the NE plane (z = 0)
    const double side = turn > 0 ? 1 : -1;
    c.centre = c.in + side * c.radius * left;
    const Vec3 from = c.in - c.centre;
    c.a0 = std::atan2(from.y(), from.x());
    c.sweep = turn;
    c.round = true;
  }
  std::vector<Vec3> out;
  const auto line = [&](const Vec3& a, const Vec3& b) {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.1)));
    for (int k = 0; k < steps; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / steps));
  };
  const auto arc = [&](const Corner& c) {
    if (!c.round) return;
    const int steps = std::max(2, static_cast<int>(std::ceil(std::abs(c.sweep) * c.radius / 0.1)));
    for (int k = 0; k < steps; ++k) {
      const double a = c.a0 + c.sweep * k / steps;
      out.push_back(c.centre + c.radius * Vec3(std::cos(a), std::sin(a), 0));
    }
  };
  // A closed loop starts where the first corner's arc ends: on the first side, heading to
  // point 1; an open path starts at point 0.
  const int segments = closed ? n : n - 1;
  for (int i = 0; i < segments; ++i) {
    line(corners[i].out, corners[(i + 1) % n].in);
    if (closed || i + 1 < n - 1) arc(corners[(i + 1) % n]);
  }
  out.push_back(closed ? corners[0].out : pts.back());
  return out;
}

}  // namespace

VanPath::VanPath(const std::vector<Vec3>& in, bool closed) : closed_(closed) {
  assert(in.size() >= 2);
  std::vector<Vec3> pts = in;
  for (auto& p : pts) p.z() = 0;
  dense_ = filleted(pts, closed && pts.size() >= 3, 6.0);
  s_.resize(dense_.size());
  s_[0] = 0;
  for (std::size_t i = 1; i < dense_.size(); ++i)
    s_[i] = s_[i - 1] + (dense_[i] - dense_[i - 1]).norm();
}

TargetState VanPath::at(double s) const {
  const double L = length_m();
  bool reversed = false;
  if (closed_) {
    s = std::fmod(s, L);
    if (s < 0) s += L;
  } else {
    s = std::fmod(s, 2 * L);
    if (s < 0) s += 2 * L;
    if (s > L) {
      s = 2 * L - s;
      reversed = true;
    }
  }
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  std::size_t i =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - s_.begin()), 1, s_.size() - 1);
  const double seg = s_[i] - s_[i - 1];
  const double f = seg > 0 ? (s - s_[i - 1]) / seg : 0;
  TargetState st;
  st.kind = TargetKind::van;
  st.world_p_m = dense_[i - 1] + f * (dense_[i] - dense_[i - 1]);
  const Vec3 d = dense_[i] - dense_[i - 1];
  st.yaw_rad = std::atan2(d.y(), d.x());
  if (reversed) st.yaw_rad = geometry::wrap_pi(st.yaw_rad + geometry::kPi);
  return st;
}

Targets::Targets(std::vector<TargetSpec> specs) : specs_(std::move(specs)) {
  for (const auto& s : specs_) {
    if (s.kind == TargetKind::van && s.path_m.size() >= 2) {
      paths_.emplace_back(s.path_m, s.closed);
    } else {
      paths_.emplace_back(std::vector<Vec3>{Vec3::Zero(), Vec3::UnitX()}, false);
    }
  }
}

std::vector<TargetState> Targets::at(double t_s) const {
  std::vector<TargetState> out;
  out.reserve(specs_.size());
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const TargetSpec& s = specs_[i];
    if (s.kind == TargetKind::van && s.path_m.size() >= 2) {
      out.push_back(paths_[i].at(s.start_offset_m + s.speed_mps * t_s));
    } else {
      out.push_back({s.kind, Vec3(s.world_p_m.x(), s.world_p_m.y(), 0), s.yaw_rad});
    }
  }
  return out;
}

std::string to_string(TargetKind k) {
  return k == TargetKind::van ? "van" : "ground_mark";
}

}  // namespace vireo::sim
