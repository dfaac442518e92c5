// The encoder-bridge's sources and pipeline, in-process (no DDS): replay resampling, the
// velocity filter delay handling (stamp = tick - group delay, angle interpolated to it),
// warm-up, recovery after a missing reading, looping; and the core estimator tracking a
// synthetic subject through the bridge's pipeline.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "svc/conversions.hpp"
#include "data/synth.hpp"
#include "encoder_bridge/joint_pipeline.hpp"
#include "encoder_bridge/replay_source.hpp"
#include "encoder_bridge/synthetic_source.hpp"
#include "estimation/estimator.hpp"
#include "model/model_io.hpp"

namespace gaitcast::bridge {
namespace {

SynthConfig clean(double rate_hz, double duration_s = 20.0) {
  SynthConfig c;
  c.rate_hz = rate_hz;
  c.duration_s = duration_s;
  c.noise_deg = 0.0;
  return c;
}

TEST(BridgePipeline, ReplayAtTheTrialRateReturnsTheTrialSamplesAndResamplesSmoothly) {
  const SynthTrial st = synthesize_walk(random_subject("r1", 2), clean(100.0, 5.0));
  ReplaySource same(st.trial, "r1", 100.0, 1.0, false);
  RawReading r;
  for (std::uint64_t i = 0; i < 400; i += 37) {
    ASSERT_TRUE(same.read(i, r));
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(r.angle_rad[static_cast<std::size_t>(c)], st.trial.angles_rad(static_cast<Eigen::Index>(i), c), 1e-12);
  }
  // Upsampled to 500 Hz: between samples the Catmull-Rom curve stays close to the true curve.
  const SynthTrial fine = synthesize_walk(random_subject("r1", 2), clean(500.0, 5.0));
  ReplaySource up(st.trial, "r1", 500.0, 1.0, false);
  double worst = 0.0;
  for (std::uint64_t i = 10; i < 2000; ++i) {
    ASSERT_TRUE(up.read(i, r));
    for (int c = 0; c < 6; ++c)
      worst = std::max(worst, std::abs(r.angle_rad[static_cast<std::size_t>(c)] - fine.truth.angles_rad(static_cast<Eigen::Index>(i), c)));
  }
  EXPECT_LT(worst, 0.2 * M_PI / 180.0) << "resampling error above 0.2 deg";
  EXPECT_FALSE(up.read(5000, r)) << "a non-looping replay ends";
  ReplaySource looping(st.trial, "r1", 100.0, 1.0, true);
  EXPECT_TRUE(looping.read(5000, r));
}

TEST(BridgePipeline, FilteredVelocitiesAreStampedAtTheInstantTheyDescribe) {
  const double rate = 500.0;
  const SynthSubject subject = random_subject("d1", 4);
  const SynthTrial truth = synthesize_walk(subject, clean(rate));
  JointPipeline pipeline(std::make_unique<SyntheticSource>(subject, clean(rate), false, false), rate, 15.0);
  EXPECT_NEAR(pipeline.delay_s(), 0.016, 0.002);
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  msg::JointState js;
  double err_at_stamp = 0.0, err_at_tick = 0.0, angle_err = 0.0;
  int n = 0, warming = 0;
  for (std::uint64_t tick = 0; tick < 5000; ++tick) {
    const auto produced = pipeline.produce(tick, static_cast<std::int64_t>(tick) * period_ns, 0, js);
    if (produced == JointPipeline::Produced::kWarmingUp) {
      ++warming;
      continue;
    }
    ASSERT_EQ(produced, JointPipeline::Produced::kSample);
    ASSERT_EQ(js.seq(), tick + 1);
    ASSERT_EQ(js.stamp_ns(), static_cast<std::int64_t>(tick) * period_ns - pipeline.delay_ns());
    ASSERT_EQ(js.source_delay_ns(), pipeline.delay_ns());
    if (tick < 200) continue;  // filter transient
    const double t_stamp = static_cast<double>(js.stamp_ns()) * 1e-9;
    const auto at = [&](double t, int c) {  // truth interpolated at time t
      const double pos = t * rate;
      const auto i = static_cast<Eigen::Index>(std::floor(pos));
      const double a = pos - static_cast<double>(i);
      return std::pair<double, double>{(1 - a) * truth.truth.velocity(i, c) + a * truth.truth.velocity(i + 1, c),
                                       (1 - a) * truth.truth.angles_rad(i, c) + a * truth.truth.angles_rad(i + 1, c)};
    };
    for (int c = 0; c < 6; ++c) {
      const auto i = static_cast<std::size_t>(c);
      ASSERT_TRUE(js.velocity_valid()[i] && js.angle_valid()[i]);
      err_at_stamp += std::pow(js.velocity_rad_s()[i] - at(t_stamp, c).first, 2);
      err_at_tick += std::pow(js.velocity_rad_s()[i] - truth.truth.velocity(static_cast<Eigen::Index>(tick), c), 2);
      angle_err = std::max(angle_err, std::abs(js.angle_rad()[i] - at(t_stamp, c).second));
    }
    ++n;
  }
  EXPECT_GT(warming, 0) << "nothing is published before the filter settled";
  EXPECT_LT(warming, 50);
  const double rms_stamp = std::sqrt(err_at_stamp / (6 * n)), rms_tick = std::sqrt(err_at_tick / (6 * n));
  std::printf("velocity RMS error vs truth: %.4f rad/s at the stamp, %.4f rad/s at the tick\n", rms_stamp, rms_tick);
  EXPECT_LT(rms_stamp, 0.35 * rms_tick) << "stamping at tick - delay must explain most of the filter lag: "
                                        << rms_stamp << " vs " << rms_tick << " rad/s";
  EXPECT_LT(angle_err, 1e-3) << "the angle is interpolated to the stamp";
}

TEST(BridgePipeline, AMissingReadingInvalidatesTheChannelUntilItsFilterSettled) {
  const double rate = 100.0;
  SynthConfig cfg = clean(rate, 30.0);
  cfg.dropout_rate_hz = 0.2;
  cfg.dropout_length_s = 0.1;
  const SynthSubject subject = random_subject("n1", 9);
  const SynthTrial st = synthesize_walk(subject, cfg);
  JointPipeline pipeline(std::make_unique<SyntheticSource>(subject, cfg, false, false), rate, 15.0);
  msg::JointState js;
  int invalid_after_dropout = 0, dropouts = 0;
  bool in_dropout = false;
  for (std::uint64_t tick = 0; tick < static_cast<std::uint64_t>(st.trial.samples()); ++tick) {
    if (pipeline.produce(tick, static_cast<std::int64_t>(tick) * 10'000'000, 0, js) != JointPipeline::Produced::kSample) continue;
    const bool dropped = st.truth.dropped[tick];
    if (dropped && !in_dropout) ++dropouts;
    if (!dropped && in_dropout) invalid_after_dropout += js.velocity_valid()[0] ? 0 : 1;
    if (dropped) {
      for (bool v : js.velocity_valid()) EXPECT_FALSE(v);
    }
    for (double v : js.velocity_rad_s()) ASSERT_TRUE(std::isfinite(v)) << "never NaN on the wire";
    for (double a : js.angle_rad()) ASSERT_TRUE(std::isfinite(a));
    in_dropout = dropped;
  }
  EXPECT_GT(dropouts, 0);
  EXPECT_EQ(invalid_after_dropout, dropouts) << "the first sample after each dropout is still settling";
}

TEST(BridgePipeline, WholeStridesEndIsTheFirstSampleOfTheLastWholeStride) {
  Eigen::VectorXd phase(1056);  // 0.3 strides, then 1 stride per 100 samples
  for (Eigen::Index i = 0; i < phase.size(); ++i) phase(i) = 0.3 + static_cast<double>(i) / 100.0;
  EXPECT_EQ(whole_strides_end(phase), 1000);  // phase 10.3: ten whole strides after sample 0
  Eigen::VectorXd short_walk = phase.head(50);
  EXPECT_EQ(whole_strides_end(short_walk), 50);
}

// A looping synthetic subject wraps after whole strides: the jump from the last sample back to
// the first is no bigger than the walk's ordinary sample-to-sample changes (before, the wrap was
// at an arbitrary phase and every subject re-initialized there).
TEST(BridgePipeline, ALoopingSyntheticWalkWrapsWithoutAPhaseJump) {
  const SynthConfig cfg = clean(100.0, 20.0);
  const SynthSubject subject = random_subject("w1", 5);
  const SynthTrial st = synthesize_walk(subject, cfg);
  const Eigen::Index cut = whole_strides_end(st.truth.phase_l);
  ASSERT_LT(cut, st.trial.samples());
  ASSERT_GT(cut, st.trial.samples() - 200) << "cut within the last stride or two";
  SyntheticSource source(subject, cfg, true, true);
  RawReading first, last, wrapped, a, b;
  ASSERT_TRUE(source.read(0, first));
  ASSERT_TRUE(source.read(static_cast<std::uint64_t>(cut - 1), last));
  ASSERT_TRUE(source.read(static_cast<std::uint64_t>(cut), wrapped));
  EXPECT_EQ(wrapped.angle_rad, first.angle_rad) << "sample `cut` is sample 0 again";
  double largest_step = 0.0;
  for (std::uint64_t t = 1; t < static_cast<std::uint64_t>(cut); ++t) {
    ASSERT_TRUE(source.read(t - 1, a));
    ASSERT_TRUE(source.read(t, b));
    for (int c = 0; c < 6; ++c) largest_step = std::max(largest_step, std::abs(b.velocity_rad_s[c] - a.velocity_rad_s[c]));
  }
  for (int c = 0; c < 6; ++c) {
    EXPECT_LT(std::abs(first.velocity_rad_s[c] - last.velocity_rad_s[c]), 2.0 * largest_step) << "channel " << c;
  }
}


// The soak's subject synth03 (seed 1) and the soak's model (GAITCAST_SYSTEM_MODEL: the same
// `gaitcast synth`/`train` commands): the model fits this subject less well, its windowed NIS
// per dof sits at ~15-55 (median 32) while the phase is within 3 % and v within 5 % of the truth. With the
// fixed divergence threshold alone (divergence_ratio 1) it crossed 30 for 30 steps every ~5 s
// and re-initialized (54 times in a 300 s soak, all this subject); measured against its own
// level (EstimatorConfig::divergence_ratio) it keeps its lock.
struct FitRun {
  int reinit = 0, locked = 0, within = 0;
  int diverged_in_swap = 0, within_after_swap = 0, locked_after_swap = 0;
  std::vector<double> nis;
};

constexpr double kSwapFrom = 60.0, kSwapTo = 63.0;  // s; legs exchanged (swap_legs)

FitRun track_synth03(double divergence_ratio, bool swap_legs = false) {
  const auto model = std::make_shared<const GaitModel>(load_model(GAITCAST_SYSTEM_MODEL));
  SynthConfig cfg;  // the bridge's: synthetic.walk_s 120, seed 1, 0.2 deg noise
  cfg.duration_s = 120.0;
  cfg.seed = 1;
  const SynthSubject subject = random_subject("synth03", 1);
  const SynthTrial truth = synthesize_walk(subject, cfg);
  JointPipeline pipeline(std::make_unique<SyntheticSource>(subject, cfg, false, false), 100.0, 15.0);
  EstimatorConfig ec;
  ec.divergence_ratio = divergence_ratio;
  GaitEstimator estimator(model, ec);
  FitRun run;
  msg::JointState js;
  svc::JointInput in;
  for (std::uint64_t tick = 0; tick + 2 < static_cast<std::uint64_t>(truth.trial.samples()); ++tick) {
    if (pipeline.produce(tick, static_cast<std::int64_t>(tick) * 10'000'000, 0, js) != JointPipeline::Produced::kSample) continue;
    if (svc::from_msg(js, 0, in)) continue;
    const double t = in.velocity.t_s;
    const bool swapped = swap_legs && t >= kSwapFrom && t < kSwapTo;
    if (swapped) in.velocity.z = (Vector6() << in.velocity.z.tail<3>(), in.velocity.z.head<3>()).finished();
    estimator.step(in.velocity);
    const GaitEstimate& e = estimator.estimate();
    run.reinit += e.reinitialized ? 1 : 0;
    if (e.diverged && t >= kSwapFrom && t < kSwapTo + 1.0) ++run.diverged_in_swap;
    if (!e.locked()) continue;
    ++run.locked;
    const double pos = static_cast<double>(js.stamp_ns()) * 1e-7;  // truth sample index at the stamp
    const auto i = static_cast<Eigen::Index>(std::floor(pos));
    const double a = pos - static_cast<double>(i);
    const double phase = (1 - a) * truth.truth.phase_l(i) + a * truth.truth.phase_l(i + 1);
    const double d = e.s_l() - phase;
    const double v_err = e.v() / truth.truth.phase_rate_hz(i) - 1.0;
    const bool within = std::abs(d - std::round(d)) < 0.03 && std::abs(v_err) < 0.05;
    run.within += within ? 1 : 0;
    if (t > kSwapTo + 2.5) {  // two strides after the swap is undone
      ++run.locked_after_swap;
      run.within_after_swap += within ? 1 : 0;
    }
    run.nis.push_back(e.nis_window_per_dof);
  }
  return run;
}

TEST(BridgePipeline, ASubjectTheModelFitsLessWellKeepsItsLockWithoutFalseDivergences) {
  FitRun fixed = track_synth03(1.0), own = track_synth03(EstimatorConfig{}.divergence_ratio);
  ASSERT_GT(own.locked, 11000);
  std::vector<double> nis = own.nis;
  std::nth_element(nis.begin(), nis.begin() + static_cast<std::ptrdiff_t>(nis.size() / 2), nis.end());
  const double median_nis = nis[nis.size() / 2];
  std::printf("synth03: median windowed NIS/dof %.1f; re-initializations %d (fixed threshold) vs %d; locked "
              "estimates within 3 %% phase / 5 %% v: %.1f %% vs %.1f %%\n",
              median_nis, fixed.reinit, own.reinit, 100.0 * fixed.within / fixed.locked, 100.0 * own.within / own.locked);
  EXPECT_GT(median_nis, 10.0) << "premise: the model fits this subject less well than the usual ~2 per dof";
  EXPECT_GT(fixed.reinit, 5) << "premise: the fixed threshold alone re-initializes this subject over and over";
  EXPECT_EQ(own.reinit, 0);
  EXPECT_GT(static_cast<double>(own.within) / own.locked, 0.98) << "and the estimate it keeps is right";
}

// ... while a real fault on that subject is still caught: legs swapped for 3 s are a
// half-cycle phase jump, far above even this subject's own level.
TEST(BridgePipeline, ASubjectTheModelFitsLessWellStillDivergesOnSwappedLegs) {
  const FitRun run = track_synth03(EstimatorConfig{}.divergence_ratio, true);
  std::printf("synth03, legs swapped %.0f-%.0f s: %d divergences then, %d re-initializations in all; after: %.1f %% "
              "within tolerance\n",
              kSwapFrom, kSwapTo, run.diverged_in_swap, run.reinit, 100.0 * run.within_after_swap / run.locked_after_swap);
  EXPECT_GE(run.diverged_in_swap, 1);
  ASSERT_GT(run.locked_after_swap, 5000);
  EXPECT_GT(static_cast<double>(run.within_after_swap) / run.locked_after_swap, 0.98);
}

}  // namespace
}  // namespace gaitcast::bridge
