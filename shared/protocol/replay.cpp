#include "protocol/replay.h"

#include <algorithm>

namespace vireo::protocol {

SeqVerdict ReplayWindow::check_and_mark(std::uint32_t session_id, std::uint32_t seq,
                                        std::int64_t send_time_ns) {
  if (session_id != session_) {
    if (session_ != 0 && send_time_ns <= latest_time_ns_) return SeqVerdict::too_old;
    session_ = session_id;
    highest_ = seq;
    seen_ = 1;
    missing_ = 0;
    latest_time_ns_ = send_time_ns;
    return SeqVerdict::new_session;
  }
  latest_time_ns_ = std::max(latest_time_ns_, send_time_ns);
  if (seq > highest_) {
    const std::uint32_t shift = seq - highest_;
    missing_ += shift - 1;
    seen_ = shift >= kWindow ? 1 : (seen_ << shift) | 1;
    highest_ = seq;
    return SeqVerdict::in_order;
  }
  const std::uint32_t back = highest_ - seq;
  if (back >= kWindow) return SeqVerdict::too_old;
  const std::uint64_t bit = std::uint64_t{1} << back;
  if (seen_ & bit) return SeqVerdict::duplicate;
  seen_ |= bit;
  if (missing_ > 0) --missing_;
  return SeqVerdict::reordered;
}

}  // namespace vireo::protocol
