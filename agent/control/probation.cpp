#include "control/probation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vireo::control {

namespace {

std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f px", v);
  return buf;
}

std::string seconds(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", v);
  return buf;
}

}  // namespace

Probation::Probation(ProbationLimits limits, std::int64_t start_ns)
    : limits_(limits), start_ns_(start_ns) {}

bool Probation::within_window(std::int64_t now_ns) const {
  return static_cast<double>(now_ns - start_ns_) * 1e-9 < limits_.window_s;
}

void Probation::observe_tick(std::int64_t now_ns, TargetState target, double error_px) {
  if (verdict_ || !within_window(now_ns)) return;
  const double in_s = static_cast<double>(now_ns - start_ns_) * 1e-9;
  if (target == TargetState::lost) {
    if (seen_target_ && limits_.on_target_lost) {
      decide(false, "target lost " + seconds(in_s) + " into the probation");
    }
    return;
  }
  if (target == TargetState::idle) return;
  seen_target_ = true;
  if (target != TargetState::tracking || !std::isfinite(error_px)) return;
  if (first_tracked_ns_ < 0) first_tracked_ns_ = now_ns;
  sum_sq_px2_ += error_px * error_px;
  ++samples_;
  const bool above = limits_.max_error_px > 0 && std::abs(error_px) > limits_.max_error_px;
  above_peak_ticks_ = above ? above_peak_ticks_ + 1 : 0;
  if (above_peak_ticks_ >= kPeakTicks) {
    decide(false, "error " + px(std::abs(error_px)) + " above the peak limit " +
                      px(limits_.max_error_px) + " " + seconds(in_s) + " into the probation");
    return;
  }
  const double tracked_s = static_cast<double>(now_ns - first_tracked_ns_) * 1e-9;
  if (limits_.max_error_rms_px > 0 && tracked_s >= kMinEvidenceS &&
      error_rms_px() > limits_.max_error_rms_px) {
    decide(false, "error RMS " + px(error_rms_px()) + " above the limit " +
                      px(limits_.max_error_rms_px) + " after " + seconds(in_s));
  }
}

void Probation::observe_link(std::int64_t now_ns, bool alive) {
  if (verdict_ || alive || !limits_.on_link_lost || !within_window(now_ns)) return;
  decide(false, "link to the ground station lost " +
                    seconds(static_cast<double>(now_ns - start_ns_) * 1e-9) +
                    " into the probation");
}

const std::optional<ProbationVerdict>& Probation::verdict(std::int64_t now_ns) {
  if (!verdict_ && !within_window(now_ns)) {
    decide(true,
           samples_ == 0
               ? "kept after " + seconds(limits_.window_s) + " (no target was tracked)"
               : "kept after " + seconds(limits_.window_s) + ", error RMS " + px(error_rms_px()));
  }
  return verdict_;
}

double Probation::time_left_s(std::int64_t now_ns) const {
  if (verdict_) return 0;
  return std::max(0.0, limits_.window_s - static_cast<double>(now_ns - start_ns_) * 1e-9);
}

double Probation::error_rms_px() const {
  return samples_ == 0 ? 0.0 : std::sqrt(sum_sq_px2_ / samples_);
}

void Probation::decide(bool keep, std::string reason) {
  verdict_ = ProbationVerdict{keep, std::move(reason), error_rms_px(), samples_};
}

}  // namespace vireo::control
