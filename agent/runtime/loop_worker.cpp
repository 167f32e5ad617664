#include "runtime/loop_worker.h"

#include "link/link.h"
#include "runtime/guarded.h"

namespace vireo::runtime {

LoopWorker::LoopWorker(std::string name, double period_s, bool lockstep)
    : lockstep_(lockstep),
      name_(name),
      meter_(std::move(name), period_s),
      thread_([this] { run(); }) {}

LoopWorker::~LoopWorker() {
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return !queued_ && !busy_; });
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void LoopWorker::submit(Job job) {
  std::unique_lock lock(mutex_);
  if (lockstep_) {
    changed_.wait(lock, [&] { return !queued_; });
  } else if (queued_) {
    ++dropped_;
  }
  queued_ = std::move(job);
  lock.unlock();
  changed_.notify_all();
}

void LoopWorker::wait_idle() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return !queued_ && !busy_; });
}

void LoopWorker::run() {
  while (true) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return queued_.has_value() || stop_; });
      if (!queued_) return;  // stop_, nothing left
      job = std::move(*queued_);
      queued_.reset();
      busy_ = true;
    }
    changed_.notify_all();  // a lock-step submit() may go on
    const std::int64_t start = link::steady_now_ns();
    const std::optional<std::string> failed = run_guarded(job);
    const std::int64_t end = link::steady_now_ns();
    {
      std::lock_guard lock(mutex_);
      busy_ = false;
      ++done_;
      meter_.mark(start, end - start);
      if (failed && failures_++ == 0) first_failure_ = *failed;
    }
    changed_.notify_all();
  }
}

protocol::LoopStat LoopWorker::stat(std::int64_t now_ns) const {
  std::lock_guard lock(mutex_);
  return meter_.stat(now_ns);
}

std::uint64_t LoopWorker::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

std::string LoopWorker::failure() const {
  std::lock_guard lock(mutex_);
  if (failures_ == 0) return {};
  return name_ + " loop: " + first_failure_ +
         (failures_ > 1 ? " (and " + std::to_string(failures_ - 1) + " more frames failed)" : "");
}

std::uint64_t LoopWorker::done() const {
  std::lock_guard lock(mutex_);
  return done_;
}

}  // namespace vireo::runtime
