#include "runtime/probation_watch.h"

#include <cmath>
#include <utility>

namespace vireo::runtime {

using protocol::ProbationStatus;
using protocol::SetController;

namespace {

constexpr std::uint8_t kOnProbation = 1, kKept = 2, kRolledBack = 3, kEndedByOperator = 4;

// The slot's error input in a tick, or NaN when the slot is not acting on the target.
double error_of(const std::string& slot, const ProbationWatch::Tick& t) {
  if (slot == "pan") return t.err_u_px;
  if (slot == "tilt") return t.err_v_px;
  // The heading controller acts only while engaged; its error input is the target's bearing.
  return t.heading_engaged ? t.bearing_u_px : std::nan("");
}

}  // namespace

ProbationWatch::ProbationWatch(control::ControllerSet& controllers, Report report, Log log)
    : controllers_(controllers), report_(std::move(report)), log_(std::move(log)) {}

std::optional<std::string> ProbationWatch::check(const SetController& c) {
  if (!std::isfinite(c.probation_s) || c.probation_s < 0 || c.probation_s > 600) {
    return "set_controller: probation_s " + std::to_string(c.probation_s) + " outside 0..600";
  }
  if (!std::isfinite(c.max_error_rms_px) || c.max_error_rms_px < 0) {
    return "set_controller: max_error_rms_px " + std::to_string(c.max_error_rms_px) +
           " is not >= 0";
  }
  if (!std::isfinite(c.max_error_px) || c.max_error_px < 0) {
    return "set_controller: max_error_px " + std::to_string(c.max_error_px) + " is not >= 0";
  }
  if (c.probation_flags &
      ~(SetController::kRollbackOnTargetLost | SetController::kRollbackOnLinkLost)) {
    return "set_controller: probation_flags " + std::to_string(c.probation_flags) +
           " has unknown bits (1 target lost, 2 link lost)";
  }
  return std::nullopt;
}

control::ProbationLimits ProbationWatch::limits_of(const SetController& c) {
  control::ProbationLimits l;
  l.window_s = c.probation_s;
  l.max_error_rms_px = c.max_error_rms_px;
  l.max_error_px = c.max_error_px;
  l.on_target_lost = (c.probation_flags & SetController::kRollbackOnTargetLost) != 0;
  l.on_link_lost = (c.probation_flags & SetController::kRollbackOnLinkLost) != 0;
  return l;
}

std::uint64_t ProbationWatch::fallback_for(const std::string& slot, std::uint64_t running) const {
  std::lock_guard lock(mutex_);
  auto it = by_slot_.find(slot);
  if (it != by_slot_.end() && it->second.ended_ns < 0 && it->second.version == running) {
    return it->second.fallback;
  }
  return running;
}

void ProbationWatch::start(const std::string& slot, std::uint64_t version, std::uint64_t fallback,
                           const control::ProbationLimits& limits, std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  if (auto it = by_slot_.find(slot); it != by_slot_.end() && it->second.ended_ns < 0) {
    end(it->second, kEndedByOperator, "replaced by version " + std::to_string(version), now_ns);
    report_(it->second.status, false);
  }
  by_slot_.erase(slot);
  if (limits.window_s <= 0) return;
  Running r{version, fallback, control::Probation(limits, now_ns), -1, {}};
  r.status.slot = slot;
  r.status.version = version;
  r.status.fallback_version = fallback;
  r.status.state = kOnProbation;
  r.status.window_s = static_cast<float>(limits.window_s);
  refresh(r, now_ns);
  auto& placed = by_slot_.emplace(slot, std::move(r)).first->second;
  log_("controller " + slot + ": version " + std::to_string(version) + " on probation for " +
       std::to_string(static_cast<int>(std::lround(limits.window_s))) + " s (falls back to " +
       std::to_string(fallback) + ")");
  report_(placed.status, false);
}

void ProbationWatch::operator_rollback(const std::string& slot, std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  auto it = by_slot_.find(slot);
  if (it == by_slot_.end() || it->second.ended_ns >= 0) return;
  end(it->second, kEndedByOperator, "the operator rolled back", now_ns);
  report_(it->second.status, false);
}

void ProbationWatch::on_tick(const Tick& t, std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  for (auto& [slot, r] : by_slot_) {
    if (r.ended_ns >= 0) continue;
    r.probation.observe_tick(now_ns, t.target, error_of(slot, t));
    settle(slot, r, now_ns);
  }
}

void ProbationWatch::on_link(bool alive, std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  for (auto& [slot, r] : by_slot_) {
    if (r.ended_ns >= 0) continue;
    r.probation.observe_link(now_ns, alive);
    settle(slot, r, now_ns);
  }
}

std::vector<ProbationStatus> ProbationWatch::tick(std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  std::vector<ProbationStatus> out;
  for (auto& [slot, r] : by_slot_) {
    if (r.ended_ns < 0) {
      settle(slot, r, now_ns);
      refresh(r, now_ns);
    }
    if (r.ended_ns < 0 || static_cast<double>(now_ns - r.ended_ns) * 1e-9 < kReportAfterS) {
      out.push_back(r.status);
    }
  }
  return out;
}

void ProbationWatch::settle(const std::string& slot, Running& r, std::int64_t now_ns) {
  const auto& verdict = r.probation.verdict(now_ns);
  if (!verdict) return;
  if (verdict->keep) {
    end(r, kKept, verdict->reason, now_ns);
    log_("controller " + slot + ": version " + std::to_string(r.version) + " " + verdict->reason);
    report_(r.status, false);
    return;
  }
  auto back = controllers_.rollback(slot, r.fallback);
  std::string reason = verdict->reason;
  if (!back)
    reason +=
        "; the rollback to version " + std::to_string(r.fallback) + " failed: " + back.error();
  end(r, kRolledBack, reason, now_ns);
  log_("controller " + slot + ": version " + std::to_string(r.version) +
       (back ? " rolled back to " + std::to_string(r.fallback) : std::string(" NOT rolled back")) +
       " on probation: " + reason);
  report_(r.status, back.ok());
}

void ProbationWatch::end(Running& r, std::uint8_t state, std::string reason, std::int64_t now_ns) {
  refresh(r, now_ns);
  r.ended_ns = now_ns;
  r.status.state = state;
  r.status.time_left_s = 0;
  r.status.reason = std::move(reason);
  if (r.status.reason.size() > 200) r.status.reason.resize(200);
}

void ProbationWatch::refresh(Running& r, std::int64_t now_ns) {
  r.status.time_left_s = static_cast<float>(r.probation.time_left_s(now_ns));
  r.status.error_rms_px = static_cast<float>(r.probation.error_rms_px());
  r.status.samples = r.probation.samples();
}

}  // namespace vireo::runtime
