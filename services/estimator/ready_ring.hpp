#pragma once
/// @file ready_ring.hpp
/// @brief The worker pool's queue of subjects with work: first in, first out, each slot at
/// most once (SubjectSlot's scheduled flag guarantees it). A slot that has had its one MHE
/// step of a turn goes back to the tail (G31, docs/method.md), so under overload every subject
/// gets the same share of steps. Sized to the maximum number of subjects: pushing allocates
/// nothing. Not thread-safe (the pool holds its mutex).

#include <cstddef>
#include <memory>
#include <vector>

namespace gaitcast::estimator {

class SubjectSlot;

class ReadyRing {
 public:
  explicit ReadyRing(std::size_t capacity) : ring_(capacity + 1) {}

  void push(std::shared_ptr<SubjectSlot> slot) {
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
  /// The oldest queued slot; nullptr when empty.
  std::shared_ptr<SubjectSlot> pop() {
    if (count_ == 0) return nullptr;
    std::shared_ptr<SubjectSlot> slot = std::move(ring_[head_]);
    head_ = (head_ + 1) % ring_.size();
    --count_;
    return slot;
  }
  std::size_t size() const { return count_; }

 private:
  std::vector<std::shared_ptr<SubjectSlot>> ring_;
  std::size_t head_ = 0, count_ = 0;
};

}  // namespace gaitcast::estimator
