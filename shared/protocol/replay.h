/// @file
/// Sequence tracking for one remote sender: replay window, duplicates, reordering, loss.
#pragma once

#include <cstdint>

namespace vireo::protocol {

/// What one authenticated datagram's (session, seq, time) means.
enum class SeqVerdict : std::uint8_t {
  in_order,     ///< accepted, the newest so far
  reordered,    ///< accepted, older than the newest but never seen
  new_session,  ///< accepted, the first of a newer sender session (the sender restarted)
  duplicate,    ///< drop: already accepted
  too_old,      ///< drop: behind the window, or from an older session
};

inline bool accepted(SeqVerdict v) {
  return v == SeqVerdict::in_order || v == SeqVerdict::reordered || v == SeqVerdict::new_session;
}

/// A 64-entry sliding window per sender session (as IPsec and DTLS use). A new session is taken
/// only if its send time is later than everything accepted from the sender before, so a capture of
/// an older session cannot be replayed after the sender restarts.
class ReplayWindow {
 public:
  static constexpr std::uint32_t kWindow = 64;

  SeqVerdict check_and_mark(std::uint32_t session_id, std::uint32_t seq, std::int64_t send_time_ns);

  /// Sequence numbers skipped and not (yet) filled in by late arrivals, this session.
  std::uint64_t missing() const { return missing_; }
  std::uint32_t session_id() const { return session_; }

 private:
  std::uint32_t session_ = 0;
  std::uint32_t highest_ = 0;
  std::uint64_t seen_ = 0;  ///< bit i: highest_ - i was accepted
  std::int64_t latest_time_ns_ = 0;
  std::uint64_t missing_ = 0;
};

}  // namespace vireo::protocol
