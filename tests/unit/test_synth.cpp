// Tests of the synthetic gait generator, part 1: realism of the curves, the population means,
// event timing and its coupling to the shape.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "data/synth.hpp"
#include "data/synth_curves.hpp"
#include "synth_test_util.hpp"

namespace gaitcast {
namespace {

using namespace synth_test;  // NOLINT: test helpers

TEST(Synth, MeanCurvesResembleNormalAdultGait) {
  struct Extremum {
    double value, at;
  };
  auto extremum = [](Joint j, double lo, double hi, bool maximum) {
    Extremum best{maximum ? -1e9 : 1e9, 0.0};
    for (double s = lo; s <= hi; s += 1e-3) {
      const double v = synth_mean_angle_deg(j, s);
      if (maximum ? v > best.value : v < best.value) best = {v, s};
    }
    return best;
  };
  // Hip: flexed ~25-30 deg at IC and late swing, max extension -10..-15 deg around s = 0.5.
  EXPECT_NEAR(synth_mean_angle_deg(Joint::Hip, 0.0), 26.0, 2.0);
  const Extremum hip_ext = extremum(Joint::Hip, 0.0, 1.0, false);
  EXPECT_NEAR(hip_ext.value, -12.0, 2.5);
  EXPECT_NEAR(hip_ext.at, 0.52, 0.05);
  EXPECT_NEAR(extremum(Joint::Hip, 0.0, 1.0, true).value, 28.0, 2.5);
  // Knee: loading-response flexion ~15-20 deg at 0.15, ~5 deg at 0.4, swing peak ~60-65 at 0.72.
  const Extremum lr = extremum(Joint::Knee, 0.05, 0.3, true);
  EXPECT_NEAR(lr.value, 18.0, 2.5);
  EXPECT_NEAR(lr.at, 0.15, 0.03);
  EXPECT_NEAR(extremum(Joint::Knee, 0.3, 0.5, false).value, 5.0, 2.0);
  const Extremum swing = extremum(Joint::Knee, 0.5, 0.9, true);
  EXPECT_NEAR(swing.value, 61.5, 3.5);
  EXPECT_NEAR(swing.at, 0.72, 0.03);
  EXPECT_GE(extremum(Joint::Knee, 0.0, 1.0, false).value, 0.0);
  // Ankle: ~-5 after IC, dorsiflexion 10-15 at ~0.45, plantarflexion -15..-20 just after TO.
  EXPECT_NEAR(extremum(Joint::Ankle, 0.0, 0.15, false).value, -5.0, 1.5);
  const Extremum dorsi = extremum(Joint::Ankle, 0.2, 0.55, true);
  EXPECT_NEAR(dorsi.value, 12.0, 2.5);
  EXPECT_NEAR(dorsi.at, 0.45, 0.04);
  const Extremum plantar = extremum(Joint::Ankle, 0.5, 0.8, false);
  EXPECT_NEAR(plantar.value, -17.5, 2.5);
  EXPECT_NEAR(plantar.at, synth_mean_event_timing(GaitEvent::TO) + 0.02, 0.02);

  EXPECT_DOUBLE_EQ(synth_mean_event_timing(GaitEvent::IC), 0.0);
  EXPECT_NEAR(synth_mean_event_timing(GaitEvent::FF), 0.13, 0.01);
  EXPECT_NEAR(synth_mean_event_timing(GaitEvent::HO), 0.425, 0.025);
  EXPECT_NEAR(synth_mean_event_timing(GaitEvent::TO), 0.62, 0.02);
}

TEST(Synth, MeanNormalizedVelocityIsTheDerivativeAndHasZeroMean) {
  for (Joint j : kAllJoints) {
    double integral = 0.0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
      const double s = (i + 0.5) / n;
      integral += synth_mean_normalized_velocity(j, s) / n;
      const double h = 1e-5;
      const double fd =
          (synth_mean_angle_deg(j, s + h) - synth_mean_angle_deg(j, s - h)) / (2 * h) * kDegToRad;
      ASSERT_NEAR(synth_mean_normalized_velocity(j, s), fd, 1e-5) << to_string(j) << " s=" << s;
    }
    EXPECT_NEAR(integral, 0.0, 1e-9) << to_string(j);
    EXPECT_NEAR(synth_mean_angle_deg(j, 1.25), synth_mean_angle_deg(j, 0.25), 1e-9);  // period 1
  }
}

TEST(Synth, PopulationMeanIsWhatStridesAverageTo) {
  // Mean T·q̇ over the strides of many random subjects, as a model learner would compute it.
  constexpr int kPoints = 50;
  std::array<std::array<double, kPoints>, kJointsPerLeg> sum{};
  int strides = 0;
  std::vector<double> fractions[kModelEvents];
  SynthConfig c = clean_config(8.0);
  for (int k = 1; k <= 200; ++k) {
    const SynthTrial st = synthesize_walk(random_subject("pop" + std::to_string(k), 5), c);
    for (int e = 0; e < kModelEvents; ++e)
      for (double x : measured_fractions(st, kModelledEvents[e])) fractions[e].push_back(x);
    for (Leg leg : kAllLegs) {
      const std::vector<double> ics = ic_times(st, leg);
      for (std::size_t i = 1; i < ics.size(); ++i, ++strides) {
        const double T = ics[i] - ics[i - 1];
        for (Joint j : kAllJoints)
          for (int p = 0; p < kPoints; ++p) {
            const Eigen::VectorXd v = st.truth.velocity.col(channel(leg, j));
            sum[static_cast<int>(j)][p] += T * sample_at(v, c.rate_hz, ics[i - 1] + T * p / kPoints);
          }
      }
    }
  }
  ASSERT_GT(strides, 2000);
  for (int e = 0; e < kModelEvents; ++e)
    EXPECT_NEAR(mean(fractions[e]), synth_mean_event_timing(kModelledEvents[e]), 0.003) << e;
  for (Joint j : kAllJoints) {
    double peak = 0.0, worst = 0.0, sq = 0.0, worst_mean_subject = 0.0, integral = 0.0;
    for (int p = 0; p < kPoints; ++p) {
      const double s = static_cast<double>(p) / kPoints;
      const double pop = synth_population_mean_normalized_velocity(j, s);
      peak = std::max(peak, std::abs(pop));
      const double err = sum[static_cast<int>(j)][p] / strides - pop;
      worst = std::max(worst, std::abs(err));
      sq += err * err / kPoints;
      worst_mean_subject = std::max(worst_mean_subject, std::abs(synth_mean_normalized_velocity(j, s) - pop));
      integral += pop / kPoints;
    }
    // Sampling error of 200 subjects (the per-subject spread is largest around push-off).
    EXPECT_LT(worst, 0.06 * peak) << to_string(j);
    EXPECT_LT(std::sqrt(sq), 0.02 * peak) << to_string(j);
    EXPECT_LT(worst_mean_subject, 0.10 * peak) << to_string(j);  // close to the mean subject
    EXPECT_NEAR(integral, 0.0, 1e-3 * peak) << to_string(j);
  }
}

TEST(Synth, RandomSubjectsStayInNormalGaitRanges) {
  for (int k = 1; k <= 10; ++k) {
    const SynthSubject subject = subject_without_offsets(k);
    const SynthTrial st = synthesize_walk(subject, clean_config(40.0));
    for (Leg leg : kAllLegs) {
      auto range = [&](Joint j) {
        const auto col = st.truth.angles_rad.col(channel(leg, j));
        return std::pair<double, double>{deg(col.minCoeff()), deg(col.maxCoeff())};
      };
      const auto hip = range(Joint::Hip), knee = range(Joint::Knee), ankle = range(Joint::Ankle);
      SCOPED_TRACE(subject.subject_id);
      EXPECT_GE(hip.first, -22.0);
      EXPECT_LE(hip.first, -3.0);  // a small-ROM subject (modes at -1.3 sd) reaches ~-5
      EXPECT_GE(hip.second, 20.0);
      EXPECT_LE(hip.second, 36.0);
      EXPECT_GE(knee.first, -3.0);
      EXPECT_LE(knee.first, 10.0);
      EXPECT_GE(knee.second, 50.0);
      EXPECT_LE(knee.second, 72.0);
      EXPECT_GE(ankle.first, -27.0);
      EXPECT_LE(ankle.first, -10.0);
      EXPECT_GE(ankle.second, 6.0);
      EXPECT_LE(ankle.second, 20.0);
    }
  }
}

TEST(Synth, EventTimingsAreNormalAndOrderedInEveryStride) {
  std::vector<double> ff, ho, to;
  for (int k = 1; k <= 8; ++k) {
    const SynthTrial st = synthesize_walk(subject_without_offsets(k), clean_config(60.0));
    for (double x : measured_fractions(st, GaitEvent::FF)) ff.push_back(x);
    for (double x : measured_fractions(st, GaitEvent::HO)) ho.push_back(x);
    for (double x : measured_fractions(st, GaitEvent::TO)) to.push_back(x);
    // Within each leg the events cycle IC, FF, HO, TO, IC, ...
    for (Leg leg : kAllLegs) {
      int expected = -1;
      for (const EventMark& e : st.trial.events) {
        if (e.leg != leg) continue;
        const int ev = static_cast<int>(e.event);
        if (expected >= 0) {
          ASSERT_EQ(ev, expected) << "at t=" << e.time_s;
        }
        expected = (ev + 1) % kEvents;
      }
    }
  }
  EXPECT_NEAR(mean(ff), 0.13, 0.02);
  EXPECT_NEAR(mean(ho), 0.42, 0.03);
  EXPECT_NEAR(mean(to), 0.62, 0.02);
  for (double x : to) EXPECT_TRUE(x > 0.54 && x < 0.70) << x;
}

TEST(Synth, EventsSitExactlyWhereTheTruePhaseCrosses) {
  SynthConfig c = clean_config(30.0, 200.0);
  c.event_jitter = 0.0;
  c.shape_jitter = 0.0;
  c.speed_drift = 0.0;
  const SynthSubject subject = subject_without_offsets(3);
  const SynthTrial st = synthesize_walk(subject, c);
  ASSERT_GT(st.trial.events.size(), 100u);
  for (const EventMark& e : st.trial.events) {
    if (e.event != GaitEvent::IC) continue;
    const double s = sample_at(phase_of(st.truth, e.leg), c.rate_hz, e.time_s);
    EXPECT_NEAR(s, std::round(s), 1e-6) << to_string(e.leg) << " IC at " << e.time_s;
  }
  // With a constant shape every stride's FF/HO/TO sits at the same fraction.
  for (GaitEvent ev : kModelledEvents) {
    const std::vector<double> f = measured_fractions(st, ev);
    const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
    EXPECT_LT(*hi - *lo, 2e-6) << to_string(ev);
  }
  // Events lie inside the trial and are sorted.
  for (std::size_t i = 0; i < st.trial.events.size(); ++i) {
    EXPECT_GE(st.trial.events[i].time_s, 0.0);
    EXPECT_LE(st.trial.events[i].time_s, st.trial.time_s(st.trial.samples() - 1));
    if (i > 0) {
      EXPECT_LE(st.trial.events[i - 1].time_s, st.trial.events[i].time_s);
    }
  }
}

TEST(Synth, EventsFollowTheShape) {
  // TO is tied to the curves, not drawn independently: peak plantarflexion follows TO by
  // about the same fraction in every stride of every subject, whatever the TO fraction.
  SynthConfig c = clean_config(40.0);
  c.event_jitter = 0.0;
  std::vector<double> lag;
  for (int k = 1; k <= 6; ++k) {
    const SynthTrial st = synthesize_walk(subject_without_offsets(k), c);
    const auto ankle = st.truth.angles_rad.col(channel(Leg::Left, Joint::Ankle));
    for (const EventMark& e : st.trial.events) {
      if (e.leg != Leg::Left || e.event != GaitEvent::TO) continue;
      const auto i0 = static_cast<Eigen::Index>(e.time_s * c.rate_hz);
      const Eigen::Index i1 = i0 + static_cast<Eigen::Index>(0.3 * c.rate_hz);
      if (i1 >= st.trial.samples()) continue;
      Eigen::Index imin = i0;
      for (Eigen::Index i = std::max<Eigen::Index>(0, i0 - 20); i < i1; ++i)
        if (ankle(i) < ankle(imin)) imin = i;
      lag.push_back(st.truth.phase_l(imin) - sample_at(st.truth.phase_l, c.rate_hz, e.time_s));
    }
  }
  ASSERT_GT(lag.size(), 100u);
  const auto [lo, hi] = std::minmax_element(lag.begin(), lag.end());
  EXPECT_GT(*lo, -0.005);
  EXPECT_LT(*hi, 0.05);
  EXPECT_LT(*hi - *lo, 0.035);
}

TEST(Synth, WarpIsMonotoneForExtremeSubjectsAndSpeeds) {
  using namespace synth_detail;
  for (double speed : {0.4, 1.0, 2.0})
    for (int combo = 0; combo < 16; ++combo) {
      std::array<double, kSynthShapeModes> z;
      for (int m = 0; m < kSynthShapeModes; ++m) z[m] = (combo >> m & 1) ? 3.0 : -3.0;
      const FeatureVec<double> f = stride_features(z, 1.0, speed);
      const std::array<double, 3> fr = event_fractions(f);
      EXPECT_LT(fr[0], fr[1]);
      EXPECT_LT(fr[1], fr[2]);
      const std::array<Dual, 3> fd = {Dual(fr[0]), Dual(fr[1]), Dual(fr[2])};
      for (int e = 0; e < 3; ++e)  // events land on the population means in warped time
        EXPECT_NEAR(warp_phase(Dual(fr[e]), fd).v, kMeanEventFraction[e], 1e-12);
      EXPECT_NEAR(warp_phase(Dual(0.0), fd).v, 0.0, 1e-15);
      for (double s = 0.0; s < 1.0; s += 1e-3) EXPECT_GT(warp_phase(Dual(s, 1.0), fd).d, 0.3) << s;
    }
}

}  // namespace
}  // namespace gaitcast
