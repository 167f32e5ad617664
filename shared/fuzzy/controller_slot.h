/// @file
/// The running controller, swapped whole while it runs (read-copy-update): the control thread
/// takes a snapshot at the start of a tick and evaluates against it for the whole tick; the I/O
/// thread compiles a new definition beside it and swaps the pointer in. A tick sees
/// the old controller or the new one, never a mix, and a definition that fails validation never
/// reaches the slot: the running one keeps running.
///
/// Thread safety: current() may be called from any number of threads at once; it never waits
/// for a validation or a compilation, only (for well under a microsecond) for a writer's pointer
/// swap: the snapshot is copied under a reader-writer spin gate that a writer closes just for the
/// swap. (Not std::atomic<std::shared_ptr>: GCC 12's unlocks a load with a relaxed store, a data
/// race that ThreadSanitizer reports.) install(), rollback() and history() may be called from any
/// thread; they are serialised among themselves. A replaced controller is freed when its last
/// snapshot is released, in whichever thread that happens: the history keeps the recent ones
/// alive, so in practice it is the writer that frees them, outside the gate.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "fuzzy/controller.h"
#include "fuzzy/problem.h"

namespace vireo::fuzzy {

class ControllerSlot {
 public:
  using Snapshot = std::shared_ptr<const Controller>;

  /// Starts with `initial` current; keeps up to `history_capacity` (>= 1) versions for rollback.
  explicit ControllerSlot(Controller initial, std::size_t history_capacity = 32);

  /// The controller to use for one whole tick. Never null.
  Snapshot current() const noexcept;

  /// Compiles and installs. Its version must be above every version installed so far; otherwise,
  /// or when the definition is invalid, nothing changes and the problems come back.
  /// Returns the version now running.
  Result<std::uint64_t> install(Definition definition);
  Result<std::uint64_t> install(Controller controller);

  /// Makes an earlier version current again; it stays in the history.
  Result<std::uint64_t> rollback(std::uint64_t version);

  /// The versions held, oldest installed first.
  std::vector<std::uint64_t> history() const;

 private:
  /// Swaps `next` in and returns the one it replaces. Caller holds writer_.
  Snapshot publish(Snapshot next);

  static constexpr std::uint32_t kWriter = 1u << 31;
  /// bit 31: a writer is swapping; the low bits: readers copying the snapshot.
  mutable std::atomic<std::uint32_t> gate_{0};
  Snapshot current_;           // guarded by gate_
  mutable std::mutex writer_;  // writers only; readers never take it
  std::deque<Snapshot> history_;
  std::size_t capacity_;
  std::uint64_t highest_ = 0;
};

}  // namespace vireo::fuzzy
