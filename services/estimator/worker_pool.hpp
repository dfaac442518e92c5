#pragma once
/// @file worker_pool.hpp
/// @brief Threads that run SubjectSlot::drain() for slots that have work.
///
/// A slot is scheduled only by the post() that found it idle, and stays out of the queue
/// until its drain() has emptied the inbox, so one subject is never processed by two workers
/// at once and its samples keep their order; different subjects run in parallel. A drain()
/// does one MHE step and hands the slot back to the tail when more waits (round robin over
/// subjects, G31). The ready queue is a ring sized to the maximum number of subjects:
/// scheduling allocates nothing.

#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "runtime/stall_watchdog.hpp"
#include "estimator/ready_ring.hpp"
#include "estimator/step_budget.hpp"
#include "estimator/subject_slot.hpp"

namespace gaitcast::estimator {

class WorkerPool {
 public:
  /// `threads` >= 1; `capacity` = the most slots that can be waiting at once. Worker i reports
  /// to watchdog slot first_slot + i. `max_steps_per_s` > 0 paces the turns (StepBudget).
  WorkerPool(int threads, std::size_t capacity, runtime::StallWatchdog& watchdog, int first_slot,
             double max_steps_per_s = 0.0);
  /// Lets queued work finish, then joins the threads.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Any thread. Called only when SubjectSlot::post() returned true.
  void schedule(std::shared_ptr<SubjectSlot> slot);
  int threads() const { return static_cast<int>(threads_.size()); }

 private:
  void run(int slot);

  std::mutex mutex_;
  std::condition_variable ready_;
  ReadyRing ring_;
  StepBudget budget_;
  bool stopping_ = false;
  runtime::StallWatchdog& watchdog_;
  std::vector<std::thread> threads_;
};

}  // namespace gaitcast::estimator
