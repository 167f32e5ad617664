#include "fuzzy/controller_slot.h"

#include <algorithm>
#include <string>

namespace vireo::fuzzy {

namespace {

inline void relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  __asm__ __volatile__("yield");
#endif
}

}  // namespace

ControllerSlot::Snapshot ControllerSlot::current() const noexcept {
  std::uint32_t g = gate_.load(std::memory_order_relaxed);
  for (;;) {
    if (!(g & kWriter) && gate_.compare_exchange_weak(g, g + 1, std::memory_order_acquire,
                                                      std::memory_order_relaxed)) {
      break;
    }
    relax();
    g = gate_.load(std::memory_order_relaxed);
  }
  Snapshot s = current_;
  gate_.fetch_sub(1, std::memory_order_release);
  return s;
}

ControllerSlot::Snapshot ControllerSlot::publish(Snapshot next) {
  // Close the gate to new readers, wait for those copying, swap, reopen.
  gate_.fetch_or(kWriter, std::memory_order_acquire);
  while ((gate_.load(std::memory_order_acquire) & ~kWriter) != 0) relax();
  std::swap(current_, next);
  gate_.store(0, std::memory_order_release);
  return next;  // the replaced one, freed by the caller outside the gate
}

ControllerSlot::ControllerSlot(Controller initial, std::size_t history_capacity)
    : capacity_(std::max<std::size_t>(1, history_capacity)) {
  auto snap = std::make_shared<const Controller>(std::move(initial));
  highest_ = snap->version();
  history_.push_back(snap);
  current_ = std::move(snap);
}

Result<std::uint64_t> ControllerSlot::install(Definition definition) {
  auto compiled = Controller::compile(std::move(definition));
  if (!compiled) return compiled.problems();
  return install(std::move(*compiled));
}

Result<std::uint64_t> ControllerSlot::install(Controller controller) {
  auto snap = std::make_shared<const Controller>(std::move(controller));
  const std::uint64_t version = snap->version();
  std::lock_guard lock(writer_);
  if (version <= highest_) {
    return Problem{ProblemCode::version_not_newer, "version",
                   std::string("version ") + std::to_string(version) + " is not above " +
                       std::to_string(highest_) + ", the highest installed"};
  }
  highest_ = version;
  history_.push_back(snap);
  publish(snap);
  // Evict the oldest; the new one, now current, is the newest.
  while (history_.size() > capacity_) history_.pop_front();
  return version;
}

Result<std::uint64_t> ControllerSlot::rollback(std::uint64_t version) {
  std::lock_guard lock(writer_);
  for (const Snapshot& s : history_) {
    if (s->version() == version) {
      publish(s);
      return version;
    }
  }
  return Problem{ProblemCode::version_unknown, "version",
                 std::string("version ") + std::to_string(version) + " is not in the history"};
}

std::vector<std::uint64_t> ControllerSlot::history() const {
  std::lock_guard lock(writer_);
  std::vector<std::uint64_t> v;
  for (const Snapshot& s : history_) v.push_back(s->version());
  return v;
}

}  // namespace vireo::fuzzy
