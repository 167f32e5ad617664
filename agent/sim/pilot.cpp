#include "sim/pilot.h"

#include <algorithm>
#include <cmath>

namespace vireo::sim {

double heading_rate(double target_yaw_rad, double yaw_rad, double gain_per_s, double max_radps) {
  return std::clamp(gain_per_s * geometry::wrap_pi(target_yaw_rad - yaw_rad), -max_radps,
                    max_radps);
}

FlightCommand PositionLoop::command(const VehicleState& s, const PositionTarget& target,
                                    double dt_s) {
  const geometry::EulerZyx e = s.euler();
  Vec3 err = target.world_p_m - s.world_p_m;
  err.z() = 0;
  Vec3 v_c = p_.position_gain_per_s * err;
  const double vmax = std::min(p_.max_speed_mps, target.max_speed_mps);
  if (v_c.norm() > vmax) v_c *= vmax / v_c.norm();
  Vec3 v_err = v_c - s.world_v_mps;
  v_err.z() = 0;
  integral_ += p_.velocity_integral_gain_per_s2 * v_err * dt_s;
  if (integral_.norm() > p_.max_integral_mps2) integral_ *= p_.max_integral_mps2 / integral_.norm();
  const Vec3 a = p_.velocity_gain_per_s * v_err + integral_;

  const double c = std::cos(e.yaw_rad), sn = std::sin(e.yaw_rad);
  const double a_fwd = c * a.x() + sn * a.y();
  const double a_right = -sn * a.x() + c * a.y();
  FlightCommand cmd;
  cmd.pitch_rad = std::clamp(-std::atan2(a_fwd, kGravity_mps2), -p_.max_tilt_rad, p_.max_tilt_rad);
  cmd.roll_rad = std::clamp(std::atan2(a_right * std::cos(cmd.pitch_rad), kGravity_mps2),
                            -p_.max_tilt_rad, p_.max_tilt_rad);
  cmd.climb_rate_mps = std::clamp(p_.altitude_gain_per_s * (s.world_p_m.z() - target.world_p_m.z()),
                                  -p_.max_climb_rate_mps, p_.max_climb_rate_mps);
  cmd.yaw_rate_radps =
      heading_rate(target.yaw_rad, e.yaw_rad, p_.heading_gain_per_s, p_.max_yaw_rate_radps);
  return cmd;
}

WaypointPilot::WaypointPilot(WaypointPlan plan, PositionLoopParams loop, double start_yaw_rad)
    : plan_(std::move(plan)), loop_(loop), yaw_target_(start_yaw_rad) {}

FlightCommand WaypointPilot::command(const VehicleState& s, double t_s, double dt_s) {
  if (plan_.waypoints.empty()) {
    return loop_.command(s, {s.world_p_m, yaw_target_, 0.0}, dt_s);
  }
  const Waypoint& wp = plan_.waypoints[index_];
  const Vec3 d = wp.world_p_m - s.world_p_m;
  const double horizontal = std::hypot(d.x(), d.y());
  if (wp.yaw_rad) {
    yaw_target_ = *wp.yaw_rad;
  } else if (horizontal > 2.0) {
    yaw_target_ = std::atan2(d.y(), d.x());
  }
  if (d.norm() < plan_.acceptance_radius_m) {
    if (!reached_at_s_) {
      reached_at_s_ = t_s;
      ++reached_;
    }
    const bool last = index_ + 1 == plan_.waypoints.size();
    if (t_s - *reached_at_s_ >= wp.hold_s && (!last || plan_.loop)) {
      index_ = last ? 0 : index_ + 1;
      reached_at_s_.reset();
    }
  }
  return loop_.command(s, {wp.world_p_m, yaw_target_, wp.speed_mps}, dt_s);
}

namespace {
// Recoveries are gentler than the maneuvers: the extremes of a manual flight are the pilot's.
PositionLoopParams gentle(PositionLoopParams p, const ManualPilotParams& m) {
  p.max_tilt_rad =
      std::min(p.max_tilt_rad, 0.7 * std::min(m.roll_amplitude_rad, m.pitch_amplitude_rad));
  return p;
}
}  // namespace

ManualPilot::ManualPilot(ManualPilotParams p, PositionLoopParams recovery_loop, std::uint64_t seed)
    : p_(p), recovery_(gentle(recovery_loop, p)), rng_(seed) {
  // The first cycle shows every movement at full amplitude.
  const double sign = rng_.uniform() < 0.5 ? -1 : 1;
  append(Maneuver::recover, 1.5, 0);
  append(Maneuver::roll_doublet, 2.4, sign * p_.roll_amplitude_rad);
  append(Maneuver::recover, p_.recovery_s, 0);
  append(Maneuver::pitch_doublet, 2.6, -sign * p_.pitch_amplitude_rad);
  append(Maneuver::recover, p_.recovery_s, 0);
  append(Maneuver::yaw_turn, 2 * geometry::kPi / p_.yaw_turn_rate_radps,
         sign * p_.yaw_turn_rate_radps);
  append(Maneuver::recover, p_.recovery_s, 0);
  append(Maneuver::circle, 6.0, p_.roll_amplitude_rad);
  append(Maneuver::recover, p_.recovery_s, 0);
}

void ManualPilot::append(Maneuver m, double duration_s, double amplitude) {
  plan_.push_back({m, plan_end_s_, duration_s, amplitude});
  plan_end_s_ += duration_s;
}

void ManualPilot::extend_to(double t_s) {
  while (plan_end_s_ <= t_s) {
    const double sign = rng_.uniform() < 0.5 ? -1 : 1;
    const double scale = rng_.uniform(0.85, 1.0);
    const int pick = static_cast<int>(rng_.uniform() * 4);
    switch (pick) {
      case 0:
        append(Maneuver::roll_doublet, rng_.uniform(1.8, 2.8),
               sign * scale * p_.roll_amplitude_rad);
        break;
      case 1:
        append(Maneuver::pitch_doublet, rng_.uniform(2.0, 3.0),
               sign * scale * p_.pitch_amplitude_rad);
        break;
      case 2: {
        const double rate = scale * p_.yaw_turn_rate_radps;
        append(Maneuver::yaw_turn, 2 * geometry::kPi / rate, sign * rate);
        break;
      }
      default:
        append(Maneuver::circle, rng_.uniform(4.0, 7.0), scale * p_.roll_amplitude_rad);
    }
    append(Maneuver::recover, p_.recovery_s * rng_.uniform(0.8, 1.3), 0);
  }
}

const std::vector<ManualPilot::Segment>& ManualPilot::segments_until(double t_s) {
  extend_to(t_s);
  return plan_;
}

FlightCommand ManualPilot::command(const VehicleState& s, double t_s, double dt_s) {
  extend_to(t_s);
  while (cursor_ + 1 < plan_.size() && plan_[cursor_ + 1].start_s <= t_s) {
    ++cursor_;
    if (plan_[cursor_].maneuver == Maneuver::recover) recovery_.reset();
  }
  const Segment& seg = plan_[cursor_];
  const double tau = t_s - seg.start_s;
  const geometry::EulerZyx e = s.euler();
  Vec3 stick = Vec3::Zero();  // roll, pitch, yaw rate
  FlightCommand recovery;
  switch (seg.maneuver) {
    case Maneuver::recover:
      recovery = recovery_.command(
          s,
          {Vec3(p_.home_world_p_m.x(), p_.home_world_p_m.y(), p_.home_world_p_m.z()), e.yaw_rad,
           4.0},
          dt_s);
      stick = Vec3(recovery.roll_rad, recovery.pitch_rad, 0);
      break;
    case Maneuver::roll_doublet:
      stick.x() = tau < seg.duration_s / 2 ? seg.amplitude : -seg.amplitude;
      break;
    case Maneuver::pitch_doublet:
      stick.y() = tau < seg.duration_s / 2 ? seg.amplitude : -seg.amplitude;
      break;
    case Maneuver::yaw_turn:
      stick.z() = seg.amplitude;
      break;
    case Maneuver::circle: {
      const double envelope = std::sin(geometry::kPi * tau / seg.duration_s);
      const double w = 2 * geometry::kPi / 3.0;
      stick.x() = seg.amplitude * envelope * std::sin(w * tau);
      stick.y() = seg.amplitude * (p_.pitch_amplitude_rad / p_.roll_amplitude_rad) * envelope *
                  std::cos(w * tau);
      break;
    }
  }
  // The hand: critically damped second order, natural frequency 1/tau.
  const double wn = 1.0 / p_.hand_time_constant_s;
  const Vec3 acc = wn * wn * (stick - hand_) - 2 * wn * hand_rate_;
  hand_rate_ += acc * dt_s;
  hand_ += hand_rate_ * dt_s;

  FlightCommand cmd;
  cmd.roll_rad = hand_.x();
  cmd.pitch_rad = hand_.y();
  cmd.yaw_rate_radps = hand_.z();
  cmd.climb_rate_mps = std::clamp(1.0 * (s.world_p_m.z() - p_.home_world_p_m.z()), -2.0, 2.0);
  return cmd;
}

}  // namespace vireo::sim
