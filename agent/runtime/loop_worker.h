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
/// Thread-safety: submit() and wait_idle() from one thread (the source thread); stat() and
/// dropped() from any.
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

 private:
  void run();

  const bool lockstep_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<Job> queued_;
  bool busy_ = false;
  bool stop_ = false;
  std::uint64_t dropped_ = 0;
  std::uint64_t done_ = 0;
  LoopMeter meter_;  // guarded by mutex_
  std::thread thread_;
};

}  // namespace vireo::runtime
