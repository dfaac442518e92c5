// Sensor faults at the estimator (issue 7, item 1; docs/reliability.md, "Sensor faults"): a
// model trained on synthetic subjects tracks another synthetic subject (known truth) while a
// fault is injected into the velocity samples it receives. For every fault:
// - every estimate is finite and inside the estimator's bounds;
// - refused samples are counted under their verdict;
// - the conformance statistic / flags show the fault (NIS, conforming, diverged, after_gap);
// - after the fault ends the estimator re-locks: it is tracking with |phase error| < 3 % of a
//   cycle on both legs and |v error| < 3 % for a whole half stride, within two strides.
// The measured recovery (s and strides) is printed per fault and recorded in
// docs/reliability.md (ctest -R EstimatorFaults --output-on-failure -V).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "data/preprocess.hpp"
#include "data/synth.hpp"
#include "estimation/estimator.hpp"
#include "learning/training.hpp"
#include "model_walk.hpp"

namespace gaitcast {
namespace {

constexpr double kPhaseTol = 0.03;  // cycles
constexpr double kSpeedTol = 0.03;  // relative
constexpr double kFaultAt = 12.0;   // s: well after the first lock
constexpr double kWalk = 28.0;      // s

std::shared_ptr<const GaitModel> model() {
  static const std::shared_ptr<const GaitModel> m = [] {
    Dataset data;
    for (int i = 1; i <= 8; ++i) {
      SynthConfig c;
      c.duration_s = 60;
      c.seed = 40 + static_cast<std::uint64_t>(i);
      data.trials.push_back(synthesize_walk(random_subject("train" + std::to_string(i), 3), c).trial);
    }
    TrainingConfig tc;
    tc.modes = 10;
    return std::make_shared<const GaitModel>(train_model(data, tc));
  }();
  return m;
}

/// One delivered sample and the truth index it came from.
struct Delivery {
  VelocitySample sample;
  Eigen::Index truth = 0;
};

/// Turns the clean sample i (truth index i) into what the estimator receives (zero or more).
using Fault = std::function<void(Eigen::Index i, const VelocitySample& clean, std::vector<Delivery>& out)>;

struct Outcome {
  std::string name;
  double fault_start = 0, fault_end = 0;
  double stride_s = 0;                 // true stride time after the fault
  double recovery_s = HUGE_VAL;        // re-locked this long after the fault ended
  double phase_err_before = 0;         // max |phase error| in the 5 s before the fault
  double during_ok = 0;                // fraction of estimates within tolerance during the fault
  double during_max_phase_err = 0;     // max |phase error| of locked estimates during the fault
  bool finite = true, in_bounds = true;
  std::uint64_t rejected[4] = {0, 0, 0, 0};
  // Flags seen from the fault's start until two strides after its end.
  double max_nis = 0, max_nis_window = 0;
  int nonconforming = 0, reinit = 0, diverged = 0, after_gap = 0, not_locked = 0;
  double recovery_strides() const { return recovery_s / stride_s; }
};

double wrap(double d) { return testing::phase_error(d, 0.0); }

Outcome run_fault(const std::string& name, const SynthConfig& cfg, double fault_start, double fault_end,
                  const Fault& fault) {
  const SynthTrial st = synthesize_walk(random_subject("victim", 11), cfg);
  const Kinematics kin = compute_kinematics(st.trial);
  GaitEstimator est(model(), EstimatorConfig{});
  Outcome o;
  o.name = name;
  o.fault_start = fault_start;
  o.fault_end = fault_end;
  struct Point {
    double t;
    bool ok;
  };
  std::vector<Point> points;
  std::vector<Delivery> batch;
  int during_n = 0, during_good = 0;
  for (Eigen::Index i = 0; i < st.trial.samples(); ++i) {
    VelocitySample clean;
    clean.t_s = st.trial.time_s(i);
    clean.z = kin.velocity.row(i).transpose();
    batch.clear();
    if (clean.t_s >= fault_start && clean.t_s < fault_end) {
      fault(i, clean, batch);
    } else {
      batch.push_back({clean, i});
    }
    for (const Delivery& d : batch) {
      // A refused sample leaves the estimate as it was (at the previous sample's time): not
      // compared with the truth at this one.
      const bool used = est.step(d.sample) == SampleVerdict::Accepted;
      const GaitEstimate& e = est.estimate();
      o.finite = o.finite && e.x.allFinite() && e.P.allFinite() && std::isfinite(e.nis);
      for (int k = 0; k < e.x.size(); ++k) {
        if (e.x(k) < est.lower_bounds()(k) - 1e-9 || e.x(k) > est.upper_bounds()(k) + 1e-9) o.in_bounds = false;
      }
      if (!used) continue;
      const double t = d.sample.t_s;
      const Eigen::Index j = d.truth;
      const double v_true = st.truth.phase_rate_hz(j);
      const double pe = std::max(std::abs(wrap(e.s_l() - st.truth.phase_l(j))), std::abs(wrap(e.s_r() - st.truth.phase_r(j))));
      const double ve = v_true > 0 ? std::abs(e.v() / v_true - 1.0) : HUGE_VAL;
      const bool ok = e.locked() && pe < kPhaseTol && ve < kSpeedTol;
      points.push_back({t, ok});
      if (std::getenv("GAITCAST_FAULT_TRACE") && t > fault_start - 0.2 && t < fault_end + 3.0 && (j % 10 == 0))
        std::printf("TRACE %s t %.2f locked %d pe %.4f ve %.4f v %.4f vtrue %.4f nisw %.1f\n", name.c_str(), t,
                    e.locked(), pe, ve, e.v(), v_true, e.nis_window_per_dof);
      if (t >= fault_start && t < fault_end) {
        ++during_n;
        during_good += ok ? 1 : 0;
        if (e.locked()) o.during_max_phase_err = std::max(o.during_max_phase_err, pe);
      }
      if (t >= fault_start - 5.0 && t < fault_start && e.locked()) o.phase_err_before = std::max(o.phase_err_before, pe);
      if (t >= fault_start && t < fault_end + 2.5) {
        o.max_nis = std::max(o.max_nis, e.nis);
        o.max_nis_window = std::max(o.max_nis_window, e.nis_window_per_dof);
        o.nonconforming += e.locked() && !e.conforming ? 1 : 0;
        o.reinit += e.reinitialized ? 1 : 0;
        o.diverged += e.diverged ? 1 : 0;
        o.after_gap += e.after_gap ? 1 : 0;
        o.not_locked += e.locked() ? 0 : 1;
      }
    }
  }
  o.during_ok = during_n > 0 ? static_cast<double>(during_good) / during_n : 1.0;
  for (int v = 0; v < 4; ++v) o.rejected[v] = est.rejected(static_cast<SampleVerdict>(v));
  const auto end_idx = static_cast<Eigen::Index>(std::min<double>(fault_end * cfg.rate_hz, st.trial.samples() - 1));
  o.stride_s = st.truth.stride_time_s(std::min<Eigen::Index>(end_idx + 300, st.trial.samples() - 1));
  // Re-locked at the first time >= fault_end from which half a stride of estimates is all ok.
  const double hold = 0.5 * o.stride_s;
  for (std::size_t a = 0; a < points.size(); ++a) {
    if (points[a].t < fault_end || !points[a].ok) continue;
    bool held = true;
    std::size_t b = a;
    for (; b < points.size() && points[b].t < points[a].t + hold; ++b) held = held && points[b].ok;
    if (held && b < points.size()) {
      o.recovery_s = std::max(0.0, points[a].t - fault_end);
      break;
    }
  }
  std::printf(
      "FAULT %-22s recovery %.2f s = %.2f strides | rejected nonfinite %llu time %llu novalid %llu | max nis %.0f, "
      "max nis/dof(window) %.1f, nonconforming steps %d, reinit %d, diverged %d, after_gap %d, unlocked steps %d | "
      "during: %.0f %% within tolerance, max phase error %.3f\n",
      name.c_str(), o.recovery_s, o.recovery_strides(), static_cast<unsigned long long>(o.rejected[1]),
      static_cast<unsigned long long>(o.rejected[2]), static_cast<unsigned long long>(o.rejected[3]), o.max_nis,
      o.max_nis_window, o.nonconforming, o.reinit, o.diverged, o.after_gap, o.not_locked,
      100.0 * o.during_ok, o.during_max_phase_err);
  return o;
}

SynthConfig walk() {
  SynthConfig c;
  c.duration_s = kWalk;
  c.seed = 777;
  return c;
}

void expect_common(const Outcome& o) {
  EXPECT_TRUE(o.finite) << o.name;
  EXPECT_TRUE(o.in_bounds) << o.name;
  EXPECT_LT(o.phase_err_before, kPhaseTol) << o.name << ": tracking before the fault";
  EXPECT_LT(o.recovery_strides(), 2.0) << o.name << ": re-lock within two strides after the fault ends";
  ::testing::Test::RecordProperty(o.name + "_recovery_s", std::to_string(o.recovery_s));
  ::testing::Test::RecordProperty(o.name + "_recovery_strides", std::to_string(o.recovery_strides()));
}

Fault pass_through() {
  return [](Eigen::Index i, const VelocitySample& s, std::vector<Delivery>& out) { out.push_back({s, i}); };
}

TEST(EstimatorFaults, NoFaultBaseline) {
  // The same walk without a fault: the reference every recovery is compared with.
  const Outcome o = run_fault("none", walk(), kFaultAt, kFaultAt + 0.01, pass_through());
  expect_common(o);
  EXPECT_EQ(o.reinit, 0);
  EXPECT_EQ(o.nonconforming, 0);
  EXPECT_LT(o.max_nis_window, 3.0);
}

TEST(EstimatorFaults, NanAndInfValuesAreRefusedAndCounted) {
  int injected = 0;
  const Outcome o = run_fault("nan_inf", walk(), kFaultAt, kFaultAt + 0.3,
                              [&](Eigen::Index i, const VelocitySample& s, std::vector<Delivery>& out) {
                                VelocitySample b = s;
                                b.z(i % 6) = (i % 2) ? std::numeric_limits<double>::quiet_NaN()
                                                     : -std::numeric_limits<double>::infinity();
                                ++injected;
                                out.push_back({b, i});
                              });
  expect_common(o);
  EXPECT_EQ(o.rejected[static_cast<int>(SampleVerdict::NonFinite)], static_cast<std::uint64_t>(injected));
  EXPECT_GE(o.after_gap, 1) << "the sample after the refused ones is flagged after_gap";
  EXPECT_EQ(o.reinit, 0) << "0.3 s of refused samples is below gap_reset_s: tracking continues";
}

TEST(EstimatorFaults, AFrozenJointIsFlaggedAndTrackingRecovers) {
  // The left knee encoder sticks for 3 s: its angle is constant, so its velocity is 0.
  const Outcome o = run_fault("frozen_knee", walk(), kFaultAt, kFaultAt + 3.0,
                              [](Eigen::Index i, const VelocitySample& s, std::vector<Delivery>& out) {
                                VelocitySample b = s;
                                b.z(channel(Leg::Left, Joint::Knee)) = 0.0;
                                out.push_back({b, i});
                              });
  expect_common(o);
  EXPECT_GT(o.nonconforming, 0) << "a frozen joint must make the conformance statistic say so";
}

TEST(EstimatorFaults, VelocitySpikesAreFlaggedAndDoNotLoseTheLock) {
  // Five single-sample spikes of 30 rad/s (an encoder glitch differentiated), 0.3 s apart.
  const Outcome o = run_fault("spikes", walk(), kFaultAt, kFaultAt + 1.5,
                              [](Eigen::Index i, const VelocitySample& s, std::vector<Delivery>& out) {
                                VelocitySample b = s;
                                if (i % 30 == 0) b.z(channel(Leg::Right, Joint::Ankle)) += 30.0;
                                out.push_back({b, i});
                              });
  expect_common(o);
  EXPECT_GT(o.max_nis, 100.0) << "a spike's innovation is far outside the model";
}

TEST(EstimatorFaults, OutOfOrderAndDuplicatedSamplesAreRefused) {
  // 2 s in which every 5th pair of samples arrives swapped, and every sample in between twice.
  int late = 0, dup = 0;
  Delivery held;
  bool holding = false;
  const Outcome o = run_fault("out_of_order_dup", walk(), kFaultAt, kFaultAt + 2.0,
                              [&](Eigen::Index i, const VelocitySample& s, std::vector<Delivery>& out) {
                                if (i % 10 == 0) {  // hold this one back: it arrives after the next
                                  held = {s, i};
                                  holding = true;
                                  return;
                                }
                                out.push_back({s, i});
                                if (holding) {
                                  out.push_back(held);
                                  holding = false;
                                  ++late;
                                } else {
                                  out.push_back({s, i});
                                  ++dup;
                                }
                              });
  expect_common(o);
  EXPECT_EQ(o.rejected[static_cast<int>(SampleVerdict::TimeNotIncreasing)], static_cast<std::uint64_t>(late + dup));
  EXPECT_EQ(o.reinit, 0);
}

TEST(EstimatorFaults, AOneSecondDropoutReinitializesAndRelocks) {
  const Outcome o = run_fault("dropout_1s", walk(), kFaultAt, kFaultAt + 1.0,
                              [](Eigen::Index, const VelocitySample&, std::vector<Delivery>&) {});
  expect_common(o);
  EXPECT_GE(o.after_gap, 1);
  EXPECT_GE(o.reinit, 1) << "1 s is above gap_reset_s (0.75 s): the phase is not trusted any more";
}

TEST(EstimatorFaults, ASuddenSpeedChangeIsFollowed) {
  // The conformance statistic of the same walk without the change: the
  // change must show well above it, not merely above a fixed number the baseline also exceeds.
  const double baseline = run_fault("none", walk(), kFaultAt, kFaultAt + 0.01, pass_through()).max_nis_window;
  for (double ratio : {1.5, 0.6}) {
    SynthConfig c = walk();
    c.speed_step_at_s = kFaultAt;
    c.speed_step_ratio = ratio;
    c.speed_step_ramp_s = 0.3;
    const Outcome o = run_fault(ratio > 1 ? "speed_up_x1.5" : "slow_down_x0.6", c, kFaultAt, kFaultAt + 0.3,
                                pass_through());
    expect_common(o);
    EXPECT_GT(o.max_nis_window, 3.0 * baseline) << "the change shows in the conformance statistic";
  }
}

TEST(EstimatorFaults, AStopAndRestartOfWalkingIsDetectedAndRelocks) {
  SynthConfig c = walk();
  c.stop_at_s = kFaultAt;
  c.stop_duration_s = 3.0;
  c.stop_ramp_s = 0.5;
  // The fault ends when the subject walks at full speed again.
  const Outcome o = run_fault("stop_restart", c, kFaultAt, kFaultAt + 4.0, pass_through());
  expect_common(o);
  EXPECT_GT(o.not_locked, 0) << "standing still must not be reported as tracked walking";
}

TEST(EstimatorFaults, SwappedLegsAreFlaggedAndTrackingRecoversWhenFixed) {
  // Left and right channels exchanged for 4 s (e.g. connectors swapped, then fixed).
  const Outcome o = run_fault("legs_swapped", walk(), kFaultAt, kFaultAt + 4.0,
                              [](Eigen::Index i, const VelocitySample& s, std::vector<Delivery>& out) {
                                VelocitySample b = s;
                                b.z.head<3>() = s.z.tail<3>();
                                b.z.tail<3>() = s.z.head<3>();
                                out.push_back({b, i});
                              });
  expect_common(o);
  EXPECT_GT(o.nonconforming, 0) << "the swap is a phase jump of half a cycle: it must not conform";
}

}  // namespace
}  // namespace gaitcast
