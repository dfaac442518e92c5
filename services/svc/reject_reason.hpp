#pragma once
/// @file reject_reason.hpp
/// @brief Why a service refused an input sample, and thread-safe counters per reason.
///
/// The names are what ServiceStatus.rejected_by_reason reports (docs/services.md lists which
/// service uses which); they are stable, tests and operators match on them.

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>

#include "estimation/sensed_events.hpp"

namespace gaitcast::svc {

enum class Reason : std::uint8_t {
  kNonFinite,       ///< NaN/Inf in a value that is marked valid (or any value of a state)
  kNoValidChannel,  ///< a JointState with every velocity validity flag false
  kTimeBackwards,   ///< stamp_ns not after the previous accepted sample's (seq increased)
  kDuplicate,       ///< the same seq as the previous accepted sample
  kOutOfOrder,      ///< an older seq (and an older stamp) than the previous accepted sample
  kBadId,           ///< empty subject or client id
  kWrongSize,       ///< sequence lengths inconsistent with the gait model (GaitState)
  kModelMismatch,   ///< GaitState.model_id is not this service's model
  kOutOfBounds,     ///< a sequence longer than its IDL bound (dropped by the DDS reader)
  kMalformed,       ///< payload could not be deserialized (e.g. a foreign type, same name)
  kSubjectLimit,    ///< a new subject beyond the configured maximum
  kBadRequest,      ///< a horizon request that cannot be answered (see its reply's detail)
  kResourceLimit,   ///< refused by the DDS reader's resource limits (QoS max_instances etc.)
  kImplausible,     ///< finite but outside any physical range (stride frequency, stamp, state size)
  /// A JointState channel whose angle stayed bit-identical for estimator.frozen_after_s while
  /// another channel moved (a stuck encoder): counted once per episode; the sample is used
  /// without that channel (velocity and angle masked) until its angle changes again.
  kFrozenChannel,
  // Sensed gait events (gaitcast/sensed_events), refused before the subject's estimator sees them:
  kEventMalformed,       ///< undeserializable, refused by the reader's resource limits, or a leg/event outside the IDL enums
  kEventUnknownSubject,  ///< no JointState seen from that subject (or forgotten): no clock to place it on
  kEventClockMismatch,   ///< stamp further than sensed_events.clock_window_s from the subject's newest JointState (G30)
  // ... and the estimator's verdicts other than accepted (core EventVerdict, G8), "event_<verdict>":
  kEventNotTracking,
  kEventUnsupported,
  kEventNonFinite,
  kEventLate,
  kEventDuplicate,
  kEventOutOfOrder,
  kEventImplausible,
  kEventInconsistent,
  kCount
};

const char* to_string(Reason reason);
/// The Reason counting a sensed event's verdict; nullopt for Accepted (counted as used).
std::optional<Reason> event_reason(EventVerdict verdict);

class ReasonCounters {
 public:
  void add(Reason r, std::uint64_t n = 1) {
    counts_[static_cast<std::size_t>(r)].fetch_add(n, std::memory_order_relaxed);
  }
  std::uint64_t get(Reason r) const {
    return counts_[static_cast<std::size_t>(r)].load(std::memory_order_relaxed);
  }
  std::uint64_t total() const {
    std::uint64_t sum = 0;
    for (const auto& c : counts_) sum += c.load(std::memory_order_relaxed);
    return sum;
  }

 private:
  std::array<std::atomic<std::uint64_t>, static_cast<std::size_t>(Reason::kCount)> counts_{};
};

}  // namespace gaitcast::svc
