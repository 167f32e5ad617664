/// @file
/// The agent's probations (issue 16): each controller version the operator applies with a
/// window runs on probation (control/probation.h); the watch feeds it every TrackingState and the
/// link's liveness, rolls the slot back to its fallback when a limit is crossed, and reports every
/// change as a ProbationStatus (to the ground stations, the flight log and the console).
///
/// The fallback is the version that ran before the first of a series of probations: a version
/// applied while another is on probation replaces it, and keeps the older fallback, so a rollback
/// never lands on a version that was never kept.
///
/// Threads: on_tick() on the tracking loop's worker, right after each controller tick, so a
/// runaway version is rolled back before the next frame whatever the I/O thread's backlog;
/// everything else on the I/O thread (commands, health). A mutex serialises the two; the reports
/// come from either thread.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "control/controller_set.h"
#include "control/probation.h"
#include "protocol/schema.h"

namespace vireo::runtime {

class ProbationWatch {
 public:
  /// A change of one slot's probation: started, kept, rolled back, ended by the operator. With
  /// a rollback, `rolled_back` is true once the slot runs the fallback again.
  using Report = std::function<void(const protocol::ProbationStatus&, bool rolled_back)>;
  using Log = std::function<void(const std::string&)>;

  /// How long a finished probation is still reported with every health, so a ground station that
  /// missed the datagram of the verdict hears it.
  static constexpr double kReportAfterS = 10;

  ProbationWatch(control::ControllerSet& controllers, Report report, Log log);

  /// The limits a SetController asks for, or why they are out of range.
  static std::optional<std::string> check(const protocol::SetController& c);
  static control::ProbationLimits limits_of(const protocol::SetController& c);

  /// What a rollback of `slot` would return to if a version were installed now.
  std::uint64_t fallback_for(const std::string& slot, std::uint64_t running) const;
  /// `version` now runs in `slot`; it is on probation with `limits` (a zero window: kept at once,
  /// nothing reported).
  void start(const std::string& slot, std::uint64_t version, std::uint64_t fallback,
             const control::ProbationLimits& limits, std::int64_t now_ns);
  /// The operator rolled `slot` back by hand: its probation, if any, ends.
  void operator_rollback(const std::string& slot, std::int64_t now_ns);

  /// One controller tick: the target's state and the slots' error inputs.
  struct Tick {
    control::TargetState target = control::TargetState::idle;
    double err_u_px = 0, err_v_px = 0, bearing_u_px = 0;
    bool heading_engaged = false;
  };
  void on_tick(const Tick& t, std::int64_t now_ns);
  /// Whether any ground station is heard now.
  void on_link(bool alive, std::int64_t now_ns);
  /// Decides windows that have passed; returns what to send with this health: every probation
  /// running or finished within kReportAfterS.
  std::vector<protocol::ProbationStatus> tick(std::int64_t now_ns);

 private:
  struct Running {
    std::uint64_t version;
    std::uint64_t fallback;
    control::Probation probation;
    std::int64_t ended_ns = -1;  ///< -1 while on probation
    protocol::ProbationStatus status;
  };
  void settle(const std::string& slot, Running& r, std::int64_t now_ns);
  void end(Running& r, std::uint8_t state, std::string reason, std::int64_t now_ns);
  static void refresh(Running& r, std::int64_t now_ns);

  control::ControllerSet& controllers_;
  Report report_;
  Log log_;
  mutable std::mutex mutex_;  ///< guards by_slot_
  std::map<std::string, Running> by_slot_;
};

}  // namespace vireo::runtime
