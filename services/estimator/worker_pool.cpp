#include "estimator/worker_pool.hpp"

#include <stdexcept>

#include "runtime/clock.hpp"

namespace gaitcast::estimator {

WorkerPool::WorkerPool(int threads, std::size_t capacity, runtime::StallWatchdog& watchdog, int first_slot,
                       double max_steps_per_s)
    : ring_(capacity), budget_(max_steps_per_s), watchdog_(watchdog) {
  if (threads < 1 || first_slot + threads > runtime::StallWatchdog::kMaxThreads) {
    throw std::invalid_argument("WorkerPool: 1..63 threads");
  }
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this, slot = first_slot + i] { run(slot); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  ready_.notify_all();
  for (auto& t : threads_) t.join();
}

void WorkerPool::schedule(std::shared_ptr<SubjectSlot> slot) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ring_.push(std::move(slot));
  }
  ready_.notify_one();
}

void WorkerPool::run(int watchdog_slot) {
  for (;;) {
    std::shared_ptr<SubjectSlot> slot;
    bool others_waiting = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_.wait(lock, [this] { return stopping_ || ring_.size() > 0; });
      slot = ring_.pop();
      if (!slot) return;  // stopping and nothing left
      others_waiting = ring_.size() > 0;  // G31: shed superseded samples only then
    }
    // Over budget: wait for this turn's instant. The subject's samples arriving meanwhile
    // supersede the queued ones, so the step is still on its newest (G31).
    if (!budget_.unlimited()) {
      const std::int64_t start = budget_.book(runtime::mono_ns());
      if (start > runtime::mono_ns()) runtime::sleep_until_mono_ns(start);
    }
    watchdog_.begin(watchdog_slot, runtime::mono_ns());
    const bool more = slot->drain(others_waiting);
    watchdog_.end(watchdog_slot);
    // Its turn is over: behind every subject already waiting (G31).
    if (more) schedule(std::move(slot));
  }
}

}  // namespace gaitcast::estimator
