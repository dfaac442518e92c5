#include "estimator/subject_slot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "runtime/clock.hpp"
#include "estimation/arrival_cost.hpp"

namespace gaitcast::estimator {

SubjectSlot::SubjectSlot(std::string subject_id, SharedContext& shared)
    : id_(std::move(subject_id)),
      shared_(shared),
      inbox_(std::max<std::size_t>(1, shared.inbox_depth)),
      events_(std::max<std::size_t>(1, shared.event_inbox_depth)),
      monitor_(shared.publish_monitor ? shared.monitor_hz : 0.0) {
  out_.subject_id(id_);
  out_.model_id(shared_.model_id);
}

SubjectSlot::~SubjectSlot() = default;

bool SubjectSlot::post(const msg::JointState& sample, std::int64_t receipt_mono_ns) {
  std::lock_guard<std::mutex> lock(inbox_mutex_);
  if (count_ == inbox_.size()) {  // the worker fell behind: fresher data wins (shed, G31)
    head_ = (head_ + 1) % inbox_.size();
    --count_;
    shared_.dropped.fetch_add(1, std::memory_order_relaxed);
    shared_.shed.fetch_add(1, std::memory_order_relaxed);
  }
  Item& item = inbox_[(head_ + count_) % inbox_.size()];
  item.tick = false;
  item.receipt_ns = receipt_mono_ns;
  item.sample = sample;
  ++count_;
  if (scheduled_) return false;
  scheduled_ = true;
  return true;
}

bool SubjectSlot::post_tick(std::int64_t now_mono_ns) {
  std::lock_guard<std::mutex> lock(inbox_mutex_);
  if (count_ > 0) return false;  // samples pending: no gap to bridge
  Item& item = inbox_[head_];
  item.tick = true;
  item.receipt_ns = now_mono_ns;
  count_ = 1;
  if (scheduled_) return false;
  scheduled_ = true;
  return true;
}

bool SubjectSlot::drain(bool others_waiting) {
  if (!estimator_) {
    // Built here, not in the listener: construction sizes every workspace. The settings were
    // validated at start-up, so this does not throw for them.
    estimator_ = std::make_unique<GaitEstimator>(shared_.model, shared_.mhe);
    const int n = state_size(shared_.model->modes());
    scratch_.resize(n, n);
  }
  // current_ is a member: a default-constructed msg::JointState registers every TypeObject of
  // the IDL (fastddsgen -typeobject), far too slow per sample; copy-assignment does not.
  Item& item = current_;
  for (;;) {
    bool event = false;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      if (event_count_ > 0) {
        current_event_ = events_[event_head_];
        event_head_ = (event_head_ + 1) % events_.size();
        --event_count_;
        event = true;
      } else if (count_ == 0) {
        scheduled_ = false;
        return false;
      } else {
        item = inbox_[head_];
        head_ = (head_ + 1) % inbox_.size();
        --count_;
        // Ticks are queued only into an empty inbox: what follows a sample is a sample.
        superseded_ = others_waiting && count_ > 0;
      }
    }
    stepped_ = false;
    try {
      if (event) {
        on_event(current_event_);
      } else if (item.tick) {
        on_tick(item.receipt_ns);
      } else {
        on_sample(item.sample, item.receipt_ns);
      }
    } catch (const std::exception&) {  // e.g. bad_alloc: drop this item, keep the subject alive
      shared_.internal_errors.fetch_add(1, std::memory_order_relaxed);
    }
    if (stepped_ && others_waiting) {
      // One MHE step per turn while others wait (G31): they go first.
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      if (count_ == 0 && event_count_ == 0) {
        scheduled_ = false;
        return false;
      }
      return true;
    }
  }
}

void SubjectSlot::on_sample(const msg::JointState& js, std::int64_t receipt_ns) {
  const std::uint64_t seq = js.seq();
  const std::int64_t stamp = js.stamp_ns();
  std::int64_t interval_ns = 0;
  if (have_last_) {
    if (seq == last_seq_) return reject(svc::Reason::kDuplicate);
    if (seq < last_seq_) {
      // A newer stamp with a lower seq is a restarted source, not an old sample.
      if (stamp <= last_stamp_ns_) return reject(svc::Reason::kOutOfOrder);
      have_last_ = false;
    } else if (stamp <= last_stamp_ns_) {
      return reject(svc::Reason::kTimeBackwards);
    } else {
      interval_ns = (stamp - last_stamp_ns_) / static_cast<std::int64_t>(seq - last_seq_);
    }
  }
  if (auto reason = svc::from_msg(js, have_origin_ ? origin_ns_ : stamp, input_)) return reject(*reason);
  if (!have_origin_) {
    origin_ns_ = stamp;
    have_origin_ = true;
  }
  if (have_last_ && seq > last_seq_ + 1) {
    shared_.gaps.fetch_add(1, std::memory_order_relaxed);
    shared_.missing.fetch_add(seq - last_seq_ - 1, std::memory_order_relaxed);
  }
  have_last_ = true;
  last_seq_ = seq;
  last_stamp_ns_ = stamp;
  if (shared_.frozen_after_ns > 0) mask_frozen_channels(stamp);
  last_wall_ns_ = js.wall_stamp_ns();
  last_joint_publish_ns_ = js.publish_mono_ns();
  last_receipt_.store(receipt_ns, std::memory_order_relaxed);

  // Decimation to the estimator rate on a grid of period_ns: a sample is used when it is at
  // most `tolerance` early, the tolerance being below half the input interval, so a 500 Hz
  // input gives exactly every 5th sample and a 120 Hz one 100 Hz on average.
  const std::int64_t period = shared_.period_ns;
  std::int64_t tolerance = period / 4;
  if (interval_ns > 0) tolerance = std::min(tolerance, interval_ns / 2);
  if (have_due_ && stamp < next_due_ns_ - tolerance) {
    shared_.decimated.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (superseded_) {
    // G31: a newer sample is waiting, so this step would be stale before it is out. Its seq,
    // stamp and channels are recorded above; the due grid is left for the newer one.
    shared_.shed.fetch_add(1, std::memory_order_relaxed);
    shared_.dropped.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  next_due_ns_ = (!have_due_ || stamp - next_due_ns_ >= period) ? stamp + period : next_due_ns_ + period;
  have_due_ = true;

  const std::int64_t t0 = runtime::mono_ns();
  const SampleVerdict verdict = estimator_->step(input_.velocity);
  const std::int64_t compute_ns = runtime::mono_ns() - t0;
  stepped_ = true;
  shared_.steps.fetch_add(1, std::memory_order_relaxed);
  switch (verdict) {
    case SampleVerdict::Accepted: break;
    case SampleVerdict::NonFinite: return reject(svc::Reason::kNonFinite);
    case SampleVerdict::TimeNotIncreasing: return reject(svc::Reason::kTimeBackwards);
    case SampleVerdict::NoValidChannel: return reject(svc::Reason::kNoValidChannel);
  }
  const GaitEstimate& est = estimator_->estimate();
  if (est.reinitialized) shared_.reinitializations.fetch_add(1, std::memory_order_relaxed);
  count_fused_at_lock_on();
  check_half_cycle_jump(est, stamp);
  svc::StateMeta meta;
  meta.joint_seq = seq;
  meta.stamp_ns = stamp;
  meta.wall_stamp_ns = js.wall_stamp_ns();
  meta.joint_publish_mono_ns = js.publish_mono_ns();
  meta.compute_ns = compute_ns;

  if (est.locked()) {
    bridging_ = false;
    last_locked_ = est;  // same sizes after the first copy: no allocation
    last_locked_angle_ = input_.angle_rad;
    last_locked_angle_valid_ = input_.angle_valid;
    last_locked_stamp_ns_ = stamp;
    have_locked_ = true;
    publish(est, input_.angle_rad, input_.angle_valid, meta, receipt_ns);
    return;
  }
  // Not tracking. A divergence means the last locked estimate is suspect: never bridge from
  // it. A restart for another reason (a long gap, repeated solver failures) is bridged.
  if (est.diverged) {
    have_locked_ = false;
    bridging_ = false;
  } else if (est.reinitialized && have_locked_) {
    bridging_ = true;
  }
  if (bridging_ && have_locked_ && stamp - last_locked_stamp_ns_ <= shared_.bridge_max_ns) {
    predict_bridge(stamp);
    bridged_.mode = est.mode;
    // Measured angles are fresher than predicted ones wherever they are valid.
    Vector6 angle = bridged_angle_;
    for (int c = 0; c < kChannels; ++c) {
      if ((input_.angle_valid >> c) & 1u) angle(c) = input_.angle_rad(c);
    }
    meta.bridging_gap = true;
    publish(bridged_, angle, static_cast<std::uint8_t>(input_.angle_valid | last_locked_angle_valid_), meta,
            receipt_ns);
    return;
  }
  bridging_ = false;
  publish(est, input_.angle_rad, input_.angle_valid, meta, receipt_ns);
}

void SubjectSlot::mask_frozen_channels(std::int64_t stamp_ns) {
  // A stuck encoder repeats one reading: the bridge differentiates it to ~0 velocity, which the
  // estimator cannot tell from a real joint at rest, and it diverged and re-initialized over and
  // over (7 times in 2 s with a frozen knee, tests/system/test_sensor_faults.cpp), tracking
  // badly until the joint moved again. Real readings carry noise: a walking joint never repeats
  // its angle bit for bit for 0.15 s while the others move. Masked, the estimator keeps
  // tracking on the other channels. All channels still (standing) is not a fault.
  bool moved[kChannels] = {};  // this channel's angle changed in this sample
  bool any_moved = false;
  for (int c = 0; c < kChannels; ++c) {
    const bool valid = (input_.angle_valid >> c) & 1u;
    const double a = input_.angle_rad(c);
    if (!valid || a != still_angle_[static_cast<std::size_t>(c)]) {
      still_angle_[static_cast<std::size_t>(c)] = valid ? a : std::numeric_limits<double>::quiet_NaN();
      still_since_ns_[static_cast<std::size_t>(c)] = stamp_ns;
      frozen_[static_cast<std::size_t>(c)] = false;
      if (valid) {
        any_moved = true;
        moved[c] = true;
      }
    }
  }
  for (int c = 0; c < kChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (moved[c] || !((input_.angle_valid >> c) & 1u)) continue;
    // This channel is still; any_moved means another one moved in this sample.
    if (!frozen_[k] && any_moved && stamp_ns - still_since_ns_[k] >= shared_.frozen_after_ns) {
      frozen_[k] = true;
      reject(svc::Reason::kFrozenChannel);
    }
    if (frozen_[k]) {
      const auto bit = static_cast<std::uint8_t>(1u << c);
      input_.velocity.valid = static_cast<std::uint8_t>(input_.velocity.valid & ~bit);
      input_.angle_valid = static_cast<std::uint8_t>(input_.angle_valid & ~bit);
    }
  }
}

void SubjectSlot::check_half_cycle_jump(const GaitEstimate& est, std::int64_t stamp_ns) {
  // The gait model is left/right symmetric, so channels of the two legs exchanged (a swapped
  // connector or configuration) are a consistent walk half a cycle later: the estimator
  // diverges at the swap and locks on again with s_l following the right leg, and nothing
  // else says so (tests/system/test_sensor_faults.cpp, docs/reliability.md). Detected here:
  // after a divergence, once tracking has conformed for 0.5 s again, the new phase is compared
  // with the last conforming estimate before it, predicted forward (at most 1.5 s: beyond
  // that a speed change could explain half a cycle). A jump by the phase offset (~0.5) is
  // counted (ServiceStatus detail "half-cycle phase jumps"): legs swapped, or locked on the
  // wrong leg before.
  constexpr int kConformingSteps = 50;
  constexpr std::int64_t kMaxSpanNs = 1'500'000'000;
  auto wrap = [](double d) { return d - std::floor(d + 0.5); };
  if (est.diverged) {
    if (have_reference_) in_episode_ = true;
    conforming_run_ = 0;
  }
  if (!est.locked() || !est.conforming) {
    conforming_run_ = 0;
    return;
  }
  ++conforming_run_;
  if (!in_episode_) {
    if (!est.diverged) {
      reference_ = est;  // same sizes after the first copy: no allocation
      reference_stamp_ns_ = stamp_ns;
      have_reference_ = true;
    }
    return;
  }
  if (stamp_ns - reference_stamp_ns_ > kMaxSpanNs) {
    in_episode_ = false;  // too long to judge; start over from this estimate
    return;
  }
  if (conforming_run_ < kConformingSteps) return;
  const double tau = static_cast<double>(stamp_ns - reference_stamp_ns_) * 1e-9;
  const double predicted = reference_.s_l() + reference_.v() * tau;
  const double jump = wrap(est.s_l() - predicted);
  const double offset = reference_.x(kIdxDs);
  if (std::abs(jump) > 0.3 && std::min(std::abs(wrap(jump - offset)), std::abs(wrap(jump + offset))) < 0.1) {
    shared_.half_cycle_jumps.fetch_add(1, std::memory_order_relaxed);
  }
  in_episode_ = false;
}

void SubjectSlot::on_tick(std::int64_t now_ns) {
  if (!have_last_ || !have_locked_ || shared_.bridge_max_ns <= 0) {
    bridge_possible_.store(false, std::memory_order_relaxed);
    return;
  }
  const std::int64_t silent = now_ns - last_receipt_.load(std::memory_order_relaxed);
  if (silent < shared_.gap_after_ns) return;  // samples are flowing
  if (!locked_.load(std::memory_order_relaxed) && !bridging_) return;
  const std::int64_t stamp = last_stamp_ns_ + silent;  // the source's time, extrapolated
  if (stamp - last_locked_stamp_ns_ > shared_.bridge_max_ns) {
    bridging_ = false;
    bridge_possible_.store(false, std::memory_order_relaxed);
    locked_.store(false, std::memory_order_relaxed);
    return;
  }
  if (stamp <= last_published_stamp_ns_) return;
  bridging_ = true;
  predict_bridge(stamp);
  bridged_.mode = estimator_->estimate().mode;
  svc::StateMeta meta;
  meta.joint_seq = last_seq_;
  meta.stamp_ns = stamp;
  meta.wall_stamp_ns = last_wall_ns_ + (stamp - last_stamp_ns_);
  meta.joint_publish_mono_ns = last_joint_publish_ns_;
  meta.bridging_gap = true;
  publish(bridged_, bridged_angle_, last_locked_angle_valid_, meta, 0);
}

void SubjectSlot::predict_bridge(std::int64_t stamp_ns) {
  const double tau = static_cast<double>(stamp_ns - last_locked_stamp_ns_) * 1e-9;
  bridged_ = last_locked_;
  propagate_state(bridged_.x, tau);  // eq. (25): s_l advances at v, the rest stays
  propagate_covariance(shared_.mhe, tau, bridged_.P, scratch_);
  bridged_.t_s = last_locked_.t_s + tau;
  bridged_.status = SolverStatus::NotRun;
  bridged_.evaluations = 0;
  bridged_.reinitialized = false;
  bridged_.diverged = false;
  shared_.predictor->predict(last_locked_, last_locked_angle_, tau, horizon_);
  for (int c = 0; c < kChannels; ++c) bridged_angle_(c) = horizon_.channel[static_cast<std::size_t>(c)].angle.value;
}

// G32: while another instance may own the subject's stream, an estimate that has not been
// locked for takeover_hold_ns would take the stream over (higher strength) with a phase the
// MHE has not converged on yet. After the hold everything is published, locked or not.
bool SubjectSlot::withhold_before_takeover(std::int64_t stamp_ns) {
  if (taken_over_ || shared_.takeover_hold_ns <= 0) return false;
  if (!out_.locked() || out_.bridging_gap()) {
    locked_since_ns_ = INT64_MIN;
    return true;
  }
  if (locked_since_ns_ == INT64_MIN) locked_since_ns_ = stamp_ns;
  taken_over_ = stamp_ns - locked_since_ns_ >= shared_.takeover_hold_ns;
  return !taken_over_;
}

void SubjectSlot::publish(const GaitEstimate& est, const Vector6& angle, std::uint8_t angle_valid,
                          const svc::StateMeta& meta_in, std::int64_t receipt_ns) {
  svc::StateMeta meta = meta_in;
  meta.seq = ++state_seq_;
  svc::to_msg(est, angle, angle_valid, meta, out_);
  const std::int64_t now = runtime::mono_ns();
  out_.publish_mono_ns(now);
  if (withhold_before_takeover(meta.stamp_ns)) {
    shared_.withheld.fetch_add(1, std::memory_order_relaxed);
  } else if (shared_.publish(out_)) {
    shared_.published.fetch_add(1, std::memory_order_relaxed);
    if (monitor_.due(meta.stamp_ns)) shared_.publish_monitor(out_);  // G55
  } else {
    shared_.publish_failures.fetch_add(1, std::memory_order_relaxed);
  }
  last_published_stamp_ns_ = meta.stamp_ns;
  locked_.store(out_.locked(), std::memory_order_relaxed);
  bridge_possible_.store(have_locked_ && shared_.bridge_max_ns > 0 && (out_.locked() || bridging_),
                         std::memory_order_relaxed);
  if (receipt_ns > 0) {
    const std::int64_t latency = now - receipt_ns;
    shared_.latency.add(latency);
    // Missed step: the estimate was not out before the next sample is due.
    if (latency > shared_.period_ns) shared_.overruns.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace gaitcast::estimator
