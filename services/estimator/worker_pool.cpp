#include "estimator/worker_pool.hpp"

#include <stdexcept>

#include "common/clock.hpp"

namespace gaitcast::estimator {

WorkerPool::WorkerPool(int threads, std::size_t capacity, svc::StallWatchdog& watchdog, int first_slot)
    : ring_(capacity + 1), watchdog_(watchdog) {
  if (threads < 1 || first_slot + threads > svc::StallWatchdog::kMaxThreads) {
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
    if (count_ == ring_.size()) {
      // Cannot happen (each slot is queued at most once and the ring holds them all), but a
      // lost slot would stall its subject forever: grow rather than drop.
      std::vector<std::shared_ptr<SubjectSlot>> bigger(ring_.size() * 2);
      for (std::size_t i = 0; i < count_; ++i) bigger[i] = std::move(ring_[(head_ + i) % ring_.size()]);
      ring_ = std::move(bigger);
      head_ = 0;
    }
    ring_[(head_ + count_) % ring_.size()] = std::move(slot);
    ++count_;
  }
  ready_.notify_one();
}

void WorkerPool::run(int watchdog_slot) {
  for (;;) {
    std::shared_ptr<SubjectSlot> slot;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_.wait(lock, [this] { return stopping_ || count_ > 0; });
      if (count_ == 0) return;  // stopping and nothing left
      slot = std::move(ring_[head_]);
      head_ = (head_ + 1) % ring_.size();
      --count_;
    }
    watchdog_.begin(watchdog_slot, svc::mono_ns());
    slot->drain();
    watchdog_.end(watchdog_slot);
  }
}

}  // namespace gaitcast::estimator
