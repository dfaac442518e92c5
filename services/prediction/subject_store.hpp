#pragma once
/// @file subject_store.hpp
/// @brief The latest estimate of every subject, shared by the state thread (writer) and the
/// request workers (readers). One mutex per subject; a snapshot is a copy into the reader's
/// own, pre-sized GaitEstimate (no allocation once sizes match). Thread-safe.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <string_view>
#include <vector>

#include <gaitcast.h>

#include "estimation/gait_estimate.hpp"

namespace gaitcast::prediction {

/// One subject's latest GaitState, converted.
struct StateSnapshot {
  GaitEstimate est;             ///< t_s = 0: the state's own instant is stamp_ns
  Vector6 angle_rad = Vector6::Zero();
  std::uint8_t angle_valid = 0;
  bool usable = false;          ///< locked or bridging a gap
  bool locked = false;
  bool bridging_gap = false;
  msg::EstimatorMode mode = msg::ESTIMATOR_WAITING_FOR_DATA;
  std::uint64_t state_seq = 0;
  std::int64_t stamp_ns = 0;
  std::int64_t receipt_mono_ns = 0;  ///< this service's clock when the state was taken
};

class SubjectStore {
 public:
  explicit SubjectStore(std::size_t max_subjects) : max_subjects_(max_subjects) {}

  /// Stores `latest` (swapped in: `latest` gets the previous contents). False when the
  /// subject is new and the store is full.
  bool update(std::string_view id, StateSnapshot& latest);
  /// Copies the subject's latest state into `out`; false for an unknown subject.
  bool snapshot(std::string_view id, StateSnapshot& out) const;
  /// Removes subjects whose latest state was received before `cutoff_mono_ns`; their ids.
  std::vector<std::string> expire(std::int64_t cutoff_mono_ns);

  struct Counts {
    std::uint32_t subjects = 0, usable = 0, stale = 0;
  };
  Counts counts(std::int64_t now_mono_ns, std::int64_t max_age_ns) const;

 private:
  struct Entry {
    mutable std::mutex mutex;
    StateSnapshot state;
  };
  const std::size_t max_subjects_;
  mutable std::shared_mutex mutex_;
  std::map<std::string, std::unique_ptr<Entry>, std::less<>> entries_;
};

}  // namespace gaitcast::prediction
