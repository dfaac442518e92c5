// SubjectSlot's sensed gait events (gaitcast/sensed_events): queued beside the joint samples,
// processed by the worker that steps the subject's estimator (it is not thread-safe).
#include <cstdlib>

#include "estimator/subject_slot.hpp"

namespace gaitcast::estimator {

bool SubjectSlot::post_event(const msg::SensedGaitEvent& sample) {
  std::lock_guard<std::mutex> lock(inbox_mutex_);
  if (event_count_ == events_.size()) {  // a burst beyond the inbox: the newest events matter most
    event_head_ = (event_head_ + 1) % events_.size();
    --event_count_;
    shared_.dropped.fetch_add(1, std::memory_order_relaxed);
  }
  events_[(event_head_ + event_count_) % events_.size()] = sample;
  ++event_count_;
  if (scheduled_) return false;
  scheduled_ = true;
  return true;
}

void SubjectSlot::count_event(EventVerdict v) {
  event_verdicts_[static_cast<std::size_t>(v)].fetch_add(1, std::memory_order_relaxed);
  if (auto reason = svc::event_reason(v)) {
    shared_.reasons.add(*reason);
  } else {
    shared_.events_used.fetch_add(1, std::memory_order_relaxed);
  }
}

void SubjectSlot::on_event(const msg::SensedGaitEvent& ev) {
  // No accepted JointState yet: no origin to place the stamp on, and nothing to correct.
  if (!have_origin_) return count_event(EventVerdict::NotTracking);
  // G30: the stamp must be on this subject's stream clock, i.e. near its newest joint stamp.
  // Another host's monotonic clock (or a restarted sensor's) is off by far more than any
  // sensor latency; screening such a stamp as late/early would hide a configuration fault.
  std::int64_t from_newest = 0;
  if (__builtin_sub_overflow(ev.stamp_ns(), last_stamp_ns_, &from_newest) ||
      std::llabs(from_newest) > shared_.event_clock_window_ns) {
    event_clock_mismatch_.fetch_add(1, std::memory_order_relaxed);
    return reject(svc::Reason::kEventClockMismatch);
  }
  EventObservation obs;
  if (auto reason = svc::from_msg(ev, origin_ns_, obs)) {
    if (*reason == svc::Reason::kEventClockMismatch) event_clock_mismatch_.fetch_add(1, std::memory_order_relaxed);
    if (*reason == svc::Reason::kEventMalformed) event_malformed_.fetch_add(1, std::memory_order_relaxed);
    return reject(*reason);
  }
  // Screening (order, duplicates, age, plausibility) and the innovation gate are the core's
  // (G8); the next GaitState carries sensed_events_used and the G9 offsets.
  count_event(estimator_->observe_event(obs));
}

void SubjectSlot::count_fused_at_lock_on() {
  // G17: reports held before lock-on and used by it; they were counted not_tracking when they came.
  const std::uint64_t now = estimator_->events_fused_at_lock_on();
  const std::uint64_t before = event_fused_at_lock_on_.load(std::memory_order_relaxed);
  if (now <= before) return;
  event_fused_at_lock_on_.store(now, std::memory_order_relaxed);
  shared_.events_used.fetch_add(now - before, std::memory_order_relaxed);
}

SubjectSlot::EventCounts SubjectSlot::event_counts() const {
  EventCounts c;
  for (std::size_t i = 0; i < c.verdict.size(); ++i) c.verdict[i] = event_verdicts_[i].load(std::memory_order_relaxed);
  c.clock_mismatch = event_clock_mismatch_.load(std::memory_order_relaxed);
  c.malformed = event_malformed_.load(std::memory_order_relaxed);
  c.fused_at_lock_on = event_fused_at_lock_on_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace gaitcast::estimator
