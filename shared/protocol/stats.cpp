#include "protocol/stats.h"

namespace vireo::protocol {
namespace {
constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kLossWindow = 10 * kSecond;
}  // namespace

void LinkStats::trim(std::int64_t now_ns) const {
  while (!recent_.empty() && now_ns - recent_.front().t_ns > kSecond) recent_.pop_front();
}

void LinkStats::on_accepted(MessageType type, SeqVerdict verdict, std::size_t bytes,
                            std::int64_t now_ns) {
  if (verdict == SeqVerdict::duplicate) {
    ++duplicated_;
    return;
  }
  if (verdict == SeqVerdict::new_session) {
    lost_closed_ += missing_now_;
    missing_now_ = 0;
    ++sessions_;
  }
  if (verdict == SeqVerdict::reordered) ++reordered_;
  ++received_;
  last_heard_ns_ = now_ns;
  recent_.push_back({now_ns, type, static_cast<std::uint32_t>(bytes)});
  trim(now_ns);
  if (marks_.empty() || now_ns - marks_.back().t_ns >= kSecond) {
    marks_.push_back({now_ns, lost(), received_});
    while (marks_.size() > 1 && now_ns - marks_.front().t_ns > kLossWindow) marks_.pop_front();
  }
}

void LinkStats::on_rejected(DropReason reason, std::int64_t) {
  if (reason == DropReason::duplicate) {
    ++duplicated_;
    return;
  }
  ++rejected_;
  const auto i = static_cast<std::size_t>(reason);
  if (i < by_reason_.size()) ++by_reason_[i];
}

void LinkStats::on_rtt(std::int64_t rtt_ns) {
  const double ms = static_cast<double>(rtt_ns) / 1e6;
  rtt_ms_ = rtt_ms_ < 0 ? ms : rtt_ms_ + 0.125 * (ms - rtt_ms_);  // RFC 6298 smoothing
}

LinkStats::Snapshot LinkStats::snapshot(std::int64_t now_ns) const {
  trim(now_ns);
  Snapshot s;
  LinkCounters& c = s.counters;
  c.received = received_;
  c.lost = lost();
  c.duplicated = duplicated_;
  c.reordered = reordered_;
  c.rejected = rejected_;
  if (!marks_.empty()) {
    const Mark& m = marks_.front();
    // Late arrivals can fill gaps that were already counted when the mark was taken, so the
    // loss since the mark can be negative: it is then none.
    const double dl = lost() > m.lost ? static_cast<double>(lost() - m.lost) : 0.0;
    const double dr = static_cast<double>(received_ - m.received);
    c.loss_pct = dl + dr > 0 ? static_cast<float>(100.0 * dl / (dl + dr)) : 0.f;
  }
  c.rtt_ms = static_cast<float>(rtt_ms_);
  c.since_heard_ms = last_heard_ns_ < 0
                         ? -1.f
                         : static_cast<float>(static_cast<double>(now_ns - last_heard_ns_) / 1e6);
  for (std::size_t i = 1; i < by_reason_.size(); ++i) {
    if (by_reason_[i])
      c.rejected_by_reason.push_back(
          {static_cast<std::uint8_t>(i), static_cast<std::uint32_t>(by_reason_[i])});
  }
  double bytes = 0;
  for (const Event& e : recent_) {
    const auto t = static_cast<std::size_t>(e.type);
    if (t < s.rate_hz.size()) s.rate_hz[t] += 1.f;
    bytes += e.bytes;
  }
  s.rx_bytes_per_s = static_cast<float>(bytes);
  s.sessions_seen = sessions_;
  s.rejected_by_reason = by_reason_;
  return s;
}

}  // namespace vireo::protocol
