/// @file
/// The thread of one vision loop (design.md §2 "Threads in the agent"). The source thread hands
/// each frame over with submit(); the loop never blocks the source except in lock-step:
///  - real time: the newest job replaces one that has not started yet (latest wins); the
///    replaced frames are counted as dropped;
///  - lock-step (--speed max): submit() waits while a job is queued, so every frame is
///    processed, in order, and the results do not depend on the machine's speed.
/// A loop whose results feed back into the source (the tracking loop commands the simulator's
/// servos) also calls wait_idle() after submit() in lock-step, so the command lands before the
/// next event.
///
/// A job that throws (a bug in the loop's code, never expected) is caught: the loop goes on with
/// the next frame, the failure is counted and failure() reports it for the owner to log and to
/// end the run with exit code 1. One bad frame does not stop a flight's other estimates.
///
/// Thread-safety: submit() and wait_idle() from one thread (the source thread); stat(),
/// dropped(), done() and failure() from any.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "runtime/loop_meter.h"

namespace vireo::runtime {

class LoopWorker {
 public:
  using Job = std::function<void()>;

  LoopWorker(std::string name, double period_s, bool lockstep);
  /// Finishes the job running and the one queued, then joins.
  ~LoopWorker();
  LoopWorker(const LoopWorker&) = delete;
  LoopWorker& operator=(const LoopWorker&) = delete;

  void submit(Job job);
  /// Returns once nothing is queued or running.
  void wait_idle();

  protocol::LoopStat stat(std::int64_t now_ns) const;
  std::uint64_t dropped() const;
  std::uint64_t done() const;
  /// "" while no job threw; else "attitude loop: <what> (and 2 more frames failed)".
  std::string failure() const;

 private:
  void run();

  const bool lockstep_;
  const std::string name_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<Job> queued_;
  bool busy_ = false;
  bool stop_ = false;
  std::uint64_t dropped_ = 0;
  std::uint64_t done_ = 0;
  std::uint64_t failures_ = 0;
  std::string first_failure_;
  LoopMeter meter_;  // guarded by mutex_
  std::thread thread_;
};

}  // namespace vireo::runtime
