#pragma once
/// @file subject_slot.hpp
/// @brief One subject inside gaitcast-estimator: its inbox, its GaitEstimator and the
/// GaitState it publishes.
///
/// Threading (actor style): post()/post_tick() are called from DDS listener threads and the
/// housekeeping thread; they only append to a bounded inbox and report whether the slot must be
/// handed to the worker pool. drain() runs on one worker at a time (the pool guarantees it:
/// a slot is queued at most once, until drain() finds the inbox empty), so the subject's
/// samples are processed in arrival order by a single thread, and the estimator needs no lock.
///
/// Per sample: seq/time checks (duplicate, out_of_order, time_backwards, gaps), from_msg
/// checks (non_finite, no_valid_channel), stuck channels masked (frozen_channel), decimation to
/// the estimator rate, one MHE step,
/// one GaitState. Gap bridging: while no sample arrives (ticks) and while the estimator
/// re-initializes after a gap, the last locked estimate is predicted forward (state, grown
/// covariance and angles) and published with bridging_gap, for at most bridge_max_s.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <gaitcast.h>

#include "svc/conversions.hpp"
#include "runtime/latency_stats.hpp"
#include "runtime/monitor_decimator.hpp"
#include "svc/reject_reason.hpp"
#include "estimation/estimator.hpp"
#include "estimation/predictor.hpp"

namespace gaitcast::estimator {

/// What every subject shares: read-only settings and thread-safe counters and writer.
struct SharedContext {
  std::shared_ptr<const GaitModel> model;
  std::string model_id;
  EstimatorConfig mhe;
  const Predictor* predictor = nullptr;  ///< const methods only: safe from every worker
  std::int64_t period_ns = 10'000'000;   ///< estimator period (1 / rate_hz)
  std::int64_t bridge_max_ns = 0;
  std::int64_t gap_after_ns = 25'000'000;  ///< silence before bridging ticks publish
  std::int64_t frozen_after_ns = 150'000'000;  ///< stuck-channel detection (0 = off)
  std::size_t inbox_depth = 16;
  std::size_t event_inbox_depth = 16;
  std::int64_t event_clock_window_ns = 5'000'000'000;  ///< G30: farther from the joint stamps = another clock
  /// G32: withhold a subject's states until it has been locked this long (0 = publish all).
  std::int64_t takeover_hold_ns = 0;
  std::atomic<std::uint64_t> withheld{0};  ///< states not written before the takeover (G32)
  /// Writes a GaitState (thread-safe); false when the write failed.
  std::function<bool(const msg::GaitState&)> publish;
  /// G55: writes the decimated copy on gaitcast/monitor/gait_state (empty: off).
  std::function<void(const msg::GaitState&)> publish_monitor;
  double monitor_hz = 0.0;
  svc::ReasonCounters reasons;
  runtime::LatencyStats latency;
  std::atomic<std::uint64_t> gaps{0}, missing{0}, decimated{0}, overruns{0}, dropped{0}, published{0},
      publish_failures{0}, reinitializations{0}, internal_errors{0}, half_cycle_jumps{0}, events_used{0};
  /// G31: due samples not stepped because a newer one of the subject was waiting (also in
  /// dropped, with the inbox overflows, which count here too), and the MHE steps done.
  std::atomic<std::uint64_t> shed{0}, steps{0};
};

class SubjectSlot {
 public:
  SubjectSlot(std::string subject_id, SharedContext& shared);
  ~SubjectSlot();

  /// Any thread. Queues a sample (dropping the oldest when full). True: schedule the slot.
  bool post(const msg::JointState& sample, std::int64_t receipt_mono_ns);
  /// Any thread. Queues a bridging tick for `now_mono_ns`. True: schedule the slot.
  bool post_tick(std::int64_t now_mono_ns);
  /// Any thread. Queues a sensed gait event in its own small inbox, so the joint samples'
  /// drop-oldest policy never evicts one (a full event inbox drops its oldest, counted as
  /// dropped). True: schedule the slot.
  bool post_event(const msg::SensedGaitEvent& sample);
  /// Worker thread: processes the inbox (queued events first: they were stamped before the
  /// samples still queued) until it is empty, or, with `others_waiting` (other subjects queued
  /// for a worker: overload), until one MHE step has been done; then a due sample with a newer
  /// one queued behind it is checked and counted but not stepped (shed, G31). Without, a
  /// backlog of this subject alone (a late burst) is stepped in order. True: more is queued
  /// and the slot stays scheduled: the caller queues it again, behind the others.
  bool drain(bool others_waiting = true);

  /// This subject's sensed events per outcome since it appeared: the estimator's verdicts
  /// (index = EventVerdict) and the refusals before it (clock mismatch, malformed). Any thread.
  struct EventCounts {
    std::array<std::uint64_t, kEventVerdicts> verdict{};
    std::uint64_t clock_mismatch = 0, malformed = 0;
    std::uint64_t fused_at_lock_on = 0;  ///< G17: of verdict[NotTracking], used at the next lock-on
    bool operator==(const EventCounts& o) const {
      return verdict == o.verdict && clock_mismatch == o.clock_mismatch && malformed == o.malformed &&
             fused_at_lock_on == o.fused_at_lock_on;
    }
  };
  EventCounts event_counts() const;
  /// The status thread's record of what it last logged for this subject (status thread only).
  EventCounts& logged_event_counts() { return logged_events_; }

  const std::string& id() const { return id_; }
  /// Local CLOCK_MONOTONIC of the last accepted sample (0 = none yet).
  std::int64_t last_receipt_ns() const { return last_receipt_.load(std::memory_order_relaxed); }
  /// True while a gap may be bridged (ticks are worth sending).
  bool bridging_possible() const { return bridge_possible_.load(std::memory_order_relaxed); }
  bool locked() const { return locked_.load(std::memory_order_relaxed); }

 private:
  struct Item {
    bool tick = false;
    std::int64_t receipt_ns = 0;
    msg::JointState sample;
  };
  void on_sample(const msg::JointState& js, std::int64_t receipt_ns);
  void on_tick(std::int64_t now_ns);
  /// A sensed event: placed on the subject's clock, checked (G30) and given to observe_event().
  void on_event(const msg::SensedGaitEvent& ev);
  void count_event(EventVerdict v);
  void count_fused_at_lock_on();  // G17
  void reject(svc::Reason r) { shared_.reasons.add(r); }
  /// Masks channels whose angle is stuck while others move (see Reason::kFrozenChannel).
  void mask_frozen_channels(std::int64_t stamp_ns);
  /// After a divergence: did the estimator lock on again half a cycle off (legs swapped)?
  void check_half_cycle_jump(const GaitEstimate& est, std::int64_t stamp_ns);
  /// Publishes out_ filled from `est`; latency/overrun accounting when receipt_ns > 0.
  bool withhold_before_takeover(std::int64_t stamp_ns);
  void publish(const GaitEstimate& est, const Vector6& angle, std::uint8_t angle_valid,
               const svc::StateMeta& meta, std::int64_t receipt_ns);
  /// last_locked_ predicted to source time stamp_ns into bridged_ / bridged_angle_.
  void predict_bridge(std::int64_t stamp_ns);

  const std::string id_;
  SharedContext& shared_;

  std::mutex inbox_mutex_;
  std::vector<Item> inbox_;  // ring
  std::size_t head_ = 0, count_ = 0;
  bool scheduled_ = false;
  Item current_;  // drain()'s copy of the item in process (built once: see drain)
  bool superseded_ = false;  // a newer sample is queued behind current_ (G31)
  bool stepped_ = false;     // on_sample ran the MHE
  std::vector<msg::SensedGaitEvent> events_;  // ring, own depth
  std::size_t event_head_ = 0, event_count_ = 0;
  msg::SensedGaitEvent current_event_;

  // Worker-owned from here on.
  std::unique_ptr<GaitEstimator> estimator_;
  bool have_last_ = false;
  std::uint64_t last_seq_ = 0;
  std::int64_t last_stamp_ns_ = 0, last_wall_ns_ = 0, last_joint_publish_ns_ = 0;
  std::int64_t origin_ns_ = 0;
  bool have_origin_ = false;
  std::int64_t next_due_ns_ = 0;
  // Stuck-channel detection: last angle per channel, since when it has not changed, masked now.
  std::array<double, kChannels> still_angle_{};
  std::array<std::int64_t, kChannels> still_since_ns_{};
  std::array<bool, kChannels> frozen_{};
  bool have_due_ = false;
  std::uint64_t state_seq_ = 0;
  std::int64_t last_published_stamp_ns_ = INT64_MIN;
  svc::JointInput input_;
  msg::GaitState out_;
  // Bridging.
  GaitEstimate last_locked_, bridged_;
  Vector6 last_locked_angle_ = Vector6::Zero(), bridged_angle_ = Vector6::Zero();
  std::uint8_t last_locked_angle_valid_ = 0;
  std::int64_t last_locked_stamp_ns_ = 0;
  bool have_locked_ = false;
  std::int64_t locked_since_ns_ = INT64_MIN;  ///< G32: stamp since which the subject is locked
  bool taken_over_ = false;                   ///< G32: the hold has passed; publish everything
  // Half-cycle jump check: the last conforming locked estimate before a divergence episode.
  GaitEstimate reference_;
  std::int64_t reference_stamp_ns_ = 0;
  bool have_reference_ = false, in_episode_ = false;
  int conforming_run_ = 0;
  bool bridging_ = false;  // currently publishing predicted states
  runtime::MonitorDecimator monitor_;  // G55
  Eigen::MatrixXd scratch_;
  HorizonPrediction horizon_;

  std::array<std::atomic<std::uint64_t>, kEventVerdicts> event_verdicts_{};
  std::atomic<std::uint64_t> event_clock_mismatch_{0}, event_malformed_{0}, event_fused_at_lock_on_{0};
  EventCounts logged_events_;

  std::atomic<std::int64_t> last_receipt_{0};
  std::atomic<bool> bridge_possible_{false};
  std::atomic<bool> locked_{false};
};

}  // namespace gaitcast::estimator
