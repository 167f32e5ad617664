/// @file
/// The agent's three servoing controllers (pan, tilt, heading), each in a fuzzy::ControllerSlot,
/// and the live-tuning operations on them (issue 6): install a whole definition sent by the
/// ground station, roll back to an earlier version, report what runs. The control loop takes a
/// snapshot of each slot per tick, so a swap lands between two ticks, never inside one.
///
/// Pure: definitions arrive as text; reading the files and receiving transfers is the runtime's.
/// Thread-safety: snapshot() from any thread (the control loop); install(), rollback() and
/// status() from any thread, serialised by the slots.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "fuzzy/controller_slot.h"

namespace vireo::control {

using Sha256 = std::array<std::uint8_t, 32>;

/// The slots, in the order the loop evaluates them.
inline constexpr std::array<std::string_view, 3> kSlotNames = {"pan", "tilt", "heading"};

struct SlotStatus {
  std::string slot;
  std::uint64_t version = 0;
  Sha256 sha256{};  ///< of the file text the running version came from
  std::vector<std::uint64_t> history;
};

class ControllerSet {
 public:
  /// One controller file's text per slot name (all of kSlotNames). Fails with every problem,
  /// each prefixed with its slot ("pan: inputs[0].range: ..."). `origin` names the files in
  /// the messages ("resources/controllers/pan.json").
  static base::Result<std::unique_ptr<ControllerSet>, std::string> create(
      const std::map<std::string, std::string>& json_by_slot,
      const std::map<std::string, std::string>& origin_by_slot = {});

  /// The controller to use for one whole tick. Precondition: `slot` is one of kSlotNames.
  fuzzy::ControllerSlot::Snapshot snapshot(std::string_view slot) const;

  /// Parses, validates and installs `json` into `slot`; its version must be above every version
  /// that slot ran. Returns the version now running, or why nothing changed: every problem,
  /// "; "-separated ("tilt: version 2 is not above 3, the highest installed").
  base::Result<std::uint64_t, std::string> install(std::string_view slot, std::string_view json);
  /// Runs an earlier version of `slot` again.
  base::Result<std::uint64_t, std::string> rollback(std::string_view slot, std::uint64_t version);

  std::vector<SlotStatus> status() const;
  /// The file text `version` of `slot` was installed from, while the slot holds that version
  /// (running or in its history).
  std::optional<std::string> file(std::string_view slot, std::uint64_t version) const;

 private:
  struct Entry {
    std::unique_ptr<fuzzy::ControllerSlot> slot;
    std::map<std::uint64_t, Sha256> sha_by_version;
    std::map<std::uint64_t, std::string> file_by_version;  ///< only versions the slot holds
    Sha256 running_sha{};
  };
  ControllerSet() = default;
  Entry* find(std::string_view slot);
  const Entry* find(std::string_view slot) const;

  std::map<std::string, Entry, std::less<>> entries_;  ///< fixed after create()
  mutable std::mutex mutex_;                           ///< guards the hashes
  std::mutex install_;  ///< one install or rollback at a time, so the hashes follow the slot
};

/// SHA-256 of `bytes`.
Sha256 sha256(std::string_view bytes);
/// Lower-case hex, the first `n` bytes ("3fa2c1d0").
std::string hex(const Sha256& digest, std::size_t n = 32);

}  // namespace vireo::control
