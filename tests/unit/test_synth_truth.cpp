// Tests of the synthetic gait generator, part 2: exactness of the exported truth, determinism,
// speed / stop / dropout options, validation and file output.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "data/synth.hpp"
#include "data/trial_io.hpp"
#include "synth_test_util.hpp"

namespace gaitcast {
namespace {

using namespace synth_test;  // NOLINT: test helpers

TEST(Synth, VelocityTruthIsTheDerivativeOfTheNoiseFreeAngle) {
  SynthConfig c = clean_config(24.0, 1000.0);
  c.speed_step_at_s = 6.0;
  c.speed_step_ratio = 1.3;
  c.stop_at_s = 12.0;
  c.stop_duration_s = 2.0;
  c.speed_drift_period_s = 10.0;
  c.speed_drift = 0.1;
  c.stride_jitter = 0.05;
  c.shape_jitter = 0.5;
  const SynthTrial st = synthesize_walk(subject_without_offsets(5), c);
  const ChannelMatrix& q = st.truth.angles_rad;
  const double h = 1.0 / c.rate_hz;
  double worst = 0.0;
  for (Eigen::Index i = 2; i + 2 < q.rows(); ++i)
    for (int ch = 0; ch < kChannels; ++ch) {
      const double fd = (q(i - 2, ch) - 8 * q(i - 1, ch) + 8 * q(i + 1, ch) - q(i + 2, ch)) / (12 * h);
      worst = std::max(worst, std::abs(fd - st.truth.velocity(i, ch)));
    }
  // Peak velocities are ~5-7 rad/s; a stencil error of 1e-4 rad/s is round-off level here.
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(st.truth.velocity.cwiseAbs().maxCoeff(), 3.0);
  EXPECT_TRUE(st.truth.velocity.allFinite());
}

TEST(Synth, StridesAreNearlyPeriodicAndExactlyWithoutVariability) {
  SynthConfig c = clean_config(30.0);
  c.shape_jitter = 0.0;
  c.stride_jitter = 0.0;
  c.speed_drift = 0.0;
  c.phase_offset_jitter = 0.0;
  const SynthTrial st = synthesize_walk(subject_without_offsets(2), c);
  const std::vector<double> ics = ic_times(st, Leg::Left);
  ASSERT_GT(ics.size(), 10u);
  for (std::size_t k = 1; k < ics.size(); ++k)
    EXPECT_NEAR(ics[k] - ics[k - 1], ics[1] - ics[0], 1e-9);
  // One stride later the angle repeats: the velocity has zero mean over a stride.
  const double T = ics[1] - ics[0];
  for (double t = 1.0; t + T < 29.0; t += 0.37)
    for (int ch = 0; ch < kChannels; ++ch) {
      const Eigen::VectorXd q = st.truth.angles_rad.col(ch), qd = st.truth.velocity.col(ch);
      EXPECT_NEAR(hermite_at(q, qd, c.rate_hz, t + T), hermite_at(q, qd, c.rate_hz, t), 1e-6);
    }
}

TEST(Synth, DeterministicForASeedAndDifferentAcrossSeeds) {
  const SynthSubject a = random_subject("synth01", 11);
  const SynthSubject b = random_subject("synth01", 11);
  EXPECT_EQ(a.shape_modes, b.shape_modes);
  EXPECT_EQ(a.preferred_stride_s, b.preferred_stride_s);
  EXPECT_NE(random_subject("synth01", 12).shape_modes, a.shape_modes);
  EXPECT_NE(random_subject("synth02", 11).shape_modes, a.shape_modes);

  SynthConfig c;
  c.duration_s = 20.0;
  c.dropout_rate_hz = 0.5;
  const SynthTrial x = synthesize_walk(a, c), y = synthesize_walk(b, c);
  EXPECT_TRUE(x.trial.angles_rad.isApprox(y.trial.angles_rad, 0.0) ||
              (x.trial.angles_rad.array().isNaN() == y.trial.angles_rad.array().isNaN()).all());
  EXPECT_EQ(x.truth.dropped, y.truth.dropped);
  EXPECT_TRUE(x.truth.phase_l == y.truth.phase_l);
  EXPECT_TRUE(x.truth.velocity == y.truth.velocity);
  ASSERT_EQ(x.trial.events.size(), y.trial.events.size());
  for (std::size_t i = 0; i < x.trial.events.size(); ++i) EXPECT_EQ(x.trial.events[i].time_s, y.trial.events[i].time_s);
  for (Eigen::Index i = 0; i < x.trial.samples(); ++i)
    for (int ch = 0; ch < kChannels; ++ch)
      if (!x.truth.dropped[i]) {
        ASSERT_EQ(x.trial.angles_rad(i, ch), y.trial.angles_rad(i, ch));
      }

  SynthConfig other = c;
  other.seed = 2;
  const SynthTrial z = synthesize_walk(a, other);
  EXPECT_GT((z.truth.velocity - x.truth.velocity).cwiseAbs().maxCoeff(), 0.1);

  // A shorter walk is a prefix of a longer one (streams are drawn in stride/sample order).
  SynthConfig longer = c;
  longer.duration_s = 40.0;
  const SynthTrial l = synthesize_walk(a, longer);
  EXPECT_TRUE(l.truth.phase_l.head(x.trial.samples()) == x.truth.phase_l);
  EXPECT_TRUE(l.truth.angles_rad.topRows(x.trial.samples()) == x.truth.angles_rad);
}

TEST(Synth, LeftRightOffsetIsNearHalfAStride) {
  for (int k = 1; k <= 5; ++k) {
    const SynthSubject s = subject_without_offsets(k);
    const SynthTrial st = synthesize_walk(s, clean_config(60.0));
    const Eigen::VectorXd d = st.truth.phase_l - st.truth.phase_r;
    EXPECT_NEAR(d.mean(), s.phase_offset, 0.004);
    EXPECT_GT(d.minCoeff(), 0.45);
    EXPECT_LT(d.maxCoeff(), 0.55);
    EXPECT_NEAR(s.phase_offset, 0.5, 0.03);
    // Right ICs fall about half a stride after left ICs.
    const std::vector<double> l = ic_times(st, Leg::Left), r = ic_times(st, Leg::Right);
    for (double tr : r) {
      const auto next = std::upper_bound(l.begin(), l.end(), tr);
      if (next == l.begin() || next == l.end()) continue;
      const double frac = (tr - *(next - 1)) / (*next - *(next - 1));
      EXPECT_NEAR(frac, 1.0 - s.phase_offset, 0.03);
    }
  }
}

TEST(Synth, StrideTimeFollowsSpeed) {
  SynthSubject s = subject_without_offsets(4);
  SynthConfig c = clean_config(70.0);
  c.speed_drift = 0.0;
  c.speed_step_at_s = 35.0;
  c.speed_step_ratio = 1.3;
  const SynthTrial st = synthesize_walk(s, c);
  const std::vector<double> ics = ic_times(st, Leg::Left);
  std::vector<double> before, after;
  for (std::size_t k = 1; k < ics.size(); ++k) {
    if (ics[k] < 34.0) before.push_back(ics[k] - ics[k - 1]);
    if (ics[k - 1] > 38.0) after.push_back(ics[k] - ics[k - 1]);
  }
  ASSERT_GT(before.size(), 20u);
  ASSERT_GT(after.size(), 20u);
  EXPECT_NEAR(mean(before), s.preferred_stride_s, 0.02 * s.preferred_stride_s);
  EXPECT_NEAR(mean(after) / mean(before), std::pow(1.3, -0.5), 0.02);
  EXPECT_NEAR(sample_at(st.truth.speed_ratio, c.rate_hz, 50.0), 1.3, 1e-9);
  EXPECT_NEAR(sample_at(st.truth.stride_time_s, c.rate_hz, 10.0), s.preferred_stride_s, 0.1);
  // Faster walking shortens the stance fraction.
  SynthConfig slow = clean_config(40.0), fast = slow;
  slow.speed_ratio = 0.6;
  fast.speed_ratio = 1.5;
  EXPECT_GT(mean(measured_fractions(synthesize_walk(s, slow), GaitEvent::TO)),
            mean(measured_fractions(synthesize_walk(s, fast), GaitEvent::TO)) + 0.03);
}

TEST(Synth, StopAndRestart) {
  SynthConfig c = clean_config(30.0);
  c.stop_at_s = 10.0;
  c.stop_ramp_s = 1.0;
  c.stop_duration_s = 4.0;
  const SynthTrial st = synthesize_walk(subject_without_offsets(6), c);
  const auto stand0 = static_cast<Eigen::Index>(11.0 * c.rate_hz), stand1 = static_cast<Eigen::Index>(15.0 * c.rate_hz);
  for (Eigen::Index i = stand0; i <= stand1; ++i) {
    EXPECT_EQ(st.truth.velocity.row(i).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(st.truth.phase_l(i), st.truth.phase_l(stand0));
    EXPECT_TRUE(std::isinf(st.truth.stride_time_s(i)));
  }
  int before = 0, after = 0;
  for (const EventMark& e : st.trial.events) {
    EXPECT_FALSE(e.time_s > 11.0 && e.time_s < 15.0) << "event while standing at " << e.time_s;
    (e.time_s < 11.0 ? before : after)++;
  }
  EXPECT_GT(before, 20);
  EXPECT_GT(after, 40);  // walking resumed
}

TEST(Synth, DropoutsAreNaNExactlyWhereTruthSaysSo) {
  SynthConfig c;
  c.duration_s = 120.0;
  c.dropout_rate_hz = 0.5;
  c.dropout_length_s = 0.1;
  const SynthTrial st = synthesize_walk(random_subject("synth07", 3), c);
  ASSERT_EQ(st.truth.dropped.size(), static_cast<std::size_t>(st.trial.samples()));
  std::size_t dropped = 0;
  for (Eigen::Index i = 0; i < st.trial.samples(); ++i) {
    const bool nan_row = st.trial.angles_rad.row(i).array().isNaN().all();
    const bool finite_row = st.trial.angles_rad.row(i).allFinite();
    ASSERT_TRUE(st.truth.dropped[i] ? nan_row : finite_row) << "sample " << i;
    dropped += st.truth.dropped[i];
  }
  // ~60 dropouts of 10 samples (overlaps merge): expect a few hundred samples.
  EXPECT_GT(dropped, 300u);
  EXPECT_LT(dropped, 1000u);
  EXPECT_TRUE(st.truth.angles_rad.allFinite());
  // Noise is as configured away from dropouts.
  const ChannelMatrix e = st.trial.angles_rad - st.truth.angles_rad;
  double ss = 0.0;
  std::size_t n = 0;
  for (Eigen::Index i = 0; i < e.rows(); ++i)
    if (!st.truth.dropped[i]) ss += e.row(i).squaredNorm(), n += kChannels;
  EXPECT_NEAR(deg(std::sqrt(ss / n)), c.noise_deg, 0.01);
}

TEST(Synth, RejectsBadConfigurationNamingTheField) {
  const SynthSubject s = random_subject("synth01", 1);
  auto message = [&](SynthConfig c) {
    try {
      synthesize_walk(s, c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SynthConfig c;
  c.rate_hz = 0.0;
  EXPECT_NE(message(c).find("rate_hz = 0"), std::string::npos) << message(c);
  c = {};
  c.duration_s = std::nan("");
  EXPECT_NE(message(c).find("duration_s"), std::string::npos);
  c = {};
  c.speed_ratio = 1.8;
  c.speed_step_at_s = 5.0;
  c.speed_step_ratio = 2.0;
  EXPECT_NE(message(c).find("highest speed_ratio"), std::string::npos);
  c = {};
  c.trial_suffix = "a/b";
  EXPECT_NE(message(c).find("trial_suffix"), std::string::npos);
  EXPECT_THROW(random_subject("bad_id", 1), std::invalid_argument);
  SynthSubject bad = s;
  bad.shape_modes.assign(5, 0.0);
  EXPECT_THROW(synthesize_walk(bad, SynthConfig{}), std::invalid_argument);
  bad = s;
  bad.phase_offset = 0.8;
  EXPECT_THROW(validate_synth_subject(bad), std::invalid_argument);
}

TEST(Synth, NamesFollowTheDataConvention) {
  SynthConfig c;
  c.duration_s = 5.0;
  const SynthTrial st = synthesize_walk(random_subject("synth03", 1), c);
  EXPECT_EQ(st.trial.subject_id, "synth03");
  EXPECT_EQ(st.trial.trial_name, "synth03_walk");
  EXPECT_DOUBLE_EQ(st.trial.rate_hz, 100.0);
  EXPECT_EQ(st.trial.samples(), 501);
  EXPECT_DOUBLE_EQ(st.trial.time_s(500), 5.0);
}

TEST(Synth, EdgeConfigurationsGiveConsistentTrials) {
  const SynthSubject subject = random_subject("synth05", 2);
  struct Case {
    double duration_s, rate_hz, stop_at_s, step_at_s;
  };
  for (const Case& k : {Case{0.001, 100.0, -1.0, -1.0}, Case{0.3, 10.0, -1.0, -1.0}, Case{3.0, 33.3, -1.0, 0.0},
                        Case{6.0, 120.0, 0.0, -1.0}, Case{6.0, 150.0, 4.0, 1.0}, Case{20.0, 1000.0, 19.5, -1.0}}) {
    SynthConfig c;
    c.duration_s = k.duration_s;
    c.rate_hz = k.rate_hz;
    c.stop_at_s = k.stop_at_s;
    c.stop_duration_s = 5.0;
    c.speed_step_at_s = k.step_at_s;
    c.speed_step_ratio = 0.7;
    c.dropout_rate_hz = 2.0;
    const SynthTrial st = synthesize_walk(subject, c);
    SCOPED_TRACE(k.duration_s);
    const Eigen::Index n = st.trial.samples();
    ASSERT_EQ(n, static_cast<Eigen::Index>(std::floor(k.duration_s * k.rate_hz + 1e-9)) + 1);
    EXPECT_EQ(st.truth.phase_l.size(), n);
    EXPECT_EQ(st.truth.phase_r.size(), n);
    EXPECT_EQ(st.truth.stride_time_s.size(), n);
    EXPECT_EQ(st.truth.velocity.rows(), n);
    EXPECT_EQ(st.truth.angles_rad.rows(), n);
    EXPECT_EQ(st.truth.dropped.size(), static_cast<std::size_t>(n));
    EXPECT_TRUE(st.truth.angles_rad.allFinite());
    EXPECT_TRUE(st.truth.velocity.allFinite());
    for (Eigen::Index i = 1; i < n; ++i) {
      ASSERT_GE(st.truth.phase_l(i), st.truth.phase_l(i - 1));  // monotone phase
      ASSERT_GE(st.truth.phase_r(i), st.truth.phase_r(i - 1));
    }
    for (std::size_t i = 0; i < st.trial.events.size(); ++i) {
      EXPECT_GE(st.trial.events[i].time_s, 0.0);
      EXPECT_LE(st.trial.events[i].time_s, st.trial.time_s(n - 1));
      if (i > 0) {
        EXPECT_LE(st.trial.events[i - 1].time_s, st.trial.events[i].time_s);
      }
    }
  }
}

TEST(Synth, WritesLoadableFilesWithTruth) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gaitcast_test_synth_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  SynthConfig c;
  c.duration_s = 12.0;
  c.dropout_rate_hz = 1.0;
  const SynthTrial st = synthesize_walk(random_subject("synth04", 9), c);
  ASSERT_TRUE(std::find(st.truth.dropped.begin(), st.truth.dropped.end(), true) != st.truth.dropped.end());
  write_synth_trial(st, dir.string());

  const Trial back = read_trial((dir / "synth04_walk.csv").string());
  EXPECT_EQ(back.subject_id, "synth04");
  EXPECT_EQ(subject_id_from_path(back.path), "synth04");
  ASSERT_EQ(back.samples(), st.trial.samples());
  for (Eigen::Index i = 0; i < back.samples(); ++i) {
    // Dropped samples are written as the noise-free truth, all others as measured.
    const auto expected = st.truth.dropped[i] ? st.truth.angles_rad.row(i) : st.trial.angles_rad.row(i);
    ASSERT_LT((back.angles_rad.row(i) - expected).cwiseAbs().maxCoeff(), 1e-9) << "sample " << i;
  }
  ASSERT_EQ(back.events.size(), st.trial.events.size());
  for (std::size_t i = 0; i < back.events.size(); ++i) {
    EXPECT_NEAR(back.events[i].time_s, st.trial.events[i].time_s, 1e-6);
    EXPECT_EQ(back.events[i].leg, st.trial.events[i].leg);
    EXPECT_EQ(back.events[i].event, st.trial.events[i].event);
  }

  std::ifstream truth(dir / "synth04_walk_truth.csv");
  std::string header, line;
  ASSERT_TRUE(std::getline(truth, header));
  EXPECT_EQ(header, "time_s,s_l,s_r,stride_time_s");
  std::size_t rows = 0;
  double t = 0, sl = 0, sr = 0, T = 0;
  while (std::getline(truth, line)) {
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &sl, &sr, &T), 4) << line;
    if (rows == 100) {
      EXPECT_NEAR(t, st.trial.time_s(100), 1e-9);
      EXPECT_NEAR(sl, st.truth.phase_l(100), 1e-9);
      EXPECT_NEAR(sr, st.truth.phase_r(100), 1e-9);
      EXPECT_NEAR(T, st.truth.stride_time_s(100), 1e-8);
    }
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<std::size_t>(st.trial.samples()));

  // The dataset loader takes the trial and files the truth as a companion, not a rejection.
  const Dataset ds = load_dataset({dir.string()});
  EXPECT_EQ(ds.trials.size(), 1u);
  EXPECT_EQ(ds.report.rejected(), 0u) << ds.report.summary();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gaitcast
