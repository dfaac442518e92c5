// Zero-lag filter, differentiation, kinematics and stride segmentation.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <Eigen/QR>
#include <numeric>

#include "data/preprocess.hpp"
#include "data/trial_io.hpp"

namespace gaitcast {
namespace {


Eigen::MatrixXd sine(double freq_hz, double rate_hz, Eigen::Index n, double amplitude = 1.0, double phase = 0.3) {
  Eigen::MatrixXd x(n, 1);
  for (Eigen::Index i = 0; i < n; ++i) x(i, 0) = amplitude * std::sin(2 * kPi * freq_hz * i / rate_hz + phase);
  return x;
}

// Amplitude and phase of the component at freq_hz over rows [b, e) (least squares on sin/cos).
std::pair<double, double> amplitude_phase(const Eigen::MatrixXd& x, double freq_hz, double rate_hz, Eigen::Index b,
                                          Eigen::Index e) {
  Eigen::MatrixXd A(e - b, 2);
  for (Eigen::Index i = b; i < e; ++i) {
    const double w = 2 * kPi * freq_hz * i / rate_hz;
    A(i - b, 0) = std::sin(w);
    A(i - b, 1) = std::cos(w);
  }
  const Eigen::Vector2d c = A.colPivHouseholderQr().solve(x.col(0).segment(b, e - b));
  return {std::hypot(c(0), c(1)), std::atan2(c(1), c(0))};
}

// filtfilt of a bilinear Butterworth: |H(f)|^2 = 1 / (1 + (tan(pi f/fs) / tan(pi fc/fs))^(2N)).
double expected_gain(double f, double fc, double fs, int order) {
  return 1.0 / (1.0 + std::pow(std::tan(kPi * f / fs) / std::tan(kPi * fc / fs), 2 * order));
}

TEST(Filter, SineBelowCutoffPassesWithoutPhaseLag) {
  const double fs = 120.0;
  const Eigen::MatrixXd x = sine(1.0, fs, 1200, 2.0, 0.3);
  const Eigen::MatrixXd y = zero_lag_lowpass(x, fs, FilterConfig{});
  const auto [amp, phase] = amplitude_phase(y, 1.0, fs, 120, 1080);
  EXPECT_LT(std::fabs(amp - 2.0) / 2.0, 0.01);
  EXPECT_NEAR(amp / 2.0, expected_gain(1.0, FilterConfig{}.cutoff_hz, fs, 2), 1e-4);
  EXPECT_NEAR(phase, 0.3, 1e-4) << "zero phase lag";
  // Edges too: odd reflection and steady-state start keep the error small there.
  EXPECT_LT((y - x).cwiseAbs().maxCoeff(), 0.02 * 2.0);
}

TEST(Filter, GainMatchesTheDocumentedDesign) {
  const double fs = 120.0;
  for (int order = 1; order <= 4; ++order) {
    FilterConfig cfg;
    cfg.order = order;
    for (const double f : {3.0, 6.0, 12.0}) {
      const Eigen::MatrixXd y = zero_lag_lowpass(sine(f, fs, 2400), fs, cfg);
      EXPECT_NEAR(amplitude_phase(y, f, fs, 240, 2160).first, expected_gain(f, cfg.cutoff_hz, fs, order), 2e-3)
          << "order " << order << ", " << f << " Hz";
    }
  }
  // -6 dB (gain 0.5) at the cutoff for the forward-backward pair, any order.
  EXPECT_NEAR(expected_gain(6.0, 6.0, fs, 3), 0.5, 1e-12);
}

TEST(Filter, ThirtyHertzIsAttenuated) {
  const double fs = 120.0;
  Eigen::MatrixXd x = sine(1.0, fs, 1200) + sine(30.0, fs, 1200, 0.5, 0.0);
  const Eigen::MatrixXd y = zero_lag_lowpass(x, fs, FilterConfig{});
  const double remaining = amplitude_phase(y, 30.0, fs, 120, 1080).first / 0.5;
  EXPECT_LT(remaining, 3e-3);  // design value 2.0e-3 (-54 dB) at 120 Hz with the 8 Hz default
  EXPECT_NEAR(amplitude_phase(y, 1.0, fs, 120, 1080).first, 1.0, 0.01);
}

TEST(Filter, KeepsStraightLinesAndFiltersColumnsIndependently) {
  Eigen::MatrixXd x(200, 2);
  for (Eigen::Index i = 0; i < 200; ++i) {
    x(i, 0) = 3.0 + 0.01 * i;
    x(i, 1) = -1.0;
  }
  const Eigen::MatrixXd y = zero_lag_lowpass(x, 100.0, FilterConfig{});
  // Odd reflection continues a line exactly; what remains is the decayed start-up transient.
  EXPECT_LT((y - x).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Filter, RejectsBadConfigurationNamingTheField) {
  const Eigen::MatrixXd x = sine(1.0, 100.0, 100);
  const auto message = [&](FilterConfig cfg, double rate) -> std::string {
    try {
      zero_lag_lowpass(x, rate, cfg);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_NE(message({50.0, 2}, 100.0).find("FilterConfig.cutoff_hz = 50"), std::string::npos);
  EXPECT_NE(message({0.0, 2}, 100.0).find("FilterConfig.cutoff_hz"), std::string::npos);
  EXPECT_NE(message({6.0, 0}, 100.0).find("FilterConfig.order = 0"), std::string::npos);
  EXPECT_NE(message({6.0, 5}, 100.0).find("FilterConfig.order = 5"), std::string::npos);
  EXPECT_NE(message({6.0, 2}, -1.0).find("rate_hz"), std::string::npos);
  EXPECT_THROW(zero_lag_lowpass(sine(1.0, 100.0, 9), 100.0, FilterConfig{}), std::invalid_argument);
  Eigen::MatrixXd with_nan = x;
  with_nan(40, 0) = std::nan("");
  EXPECT_THROW(zero_lag_lowpass(with_nan, 100.0, FilterConfig{}), std::invalid_argument);
}

TEST(Differentiate, CentralDifferencesMatchAnalyticDerivative) {
  const double fs = 120.0;
  const double f = 1.0;
  const double w = 2 * kPi * f;
  const Eigen::MatrixXd x = sine(f, fs, 600, 1.0, 0.0);
  const Eigen::MatrixXd d = differentiate(x, fs);
  for (Eigen::Index i = 1; i < 599; ++i) EXPECT_NEAR(d(i, 0), w * std::cos(w * i / fs), 1e-3 * w);
  // Exact on a quadratic inside, first order at the ends.
  Eigen::MatrixXd q(5, 1);
  q << 0, 1, 4, 9, 16;  // t^2 at 1 Hz
  const Eigen::MatrixXd dq = differentiate(q, 1.0);
  EXPECT_DOUBLE_EQ(dq(2, 0), 4.0);
  EXPECT_DOUBLE_EQ(dq(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(dq(4, 0), 7.0);
  EXPECT_THROW(differentiate(Eigen::MatrixXd(1, 1), fs), std::invalid_argument);
}

TEST(Kinematics, DerivativesOfASlowSineMatchAnalytic) {
  Trial t;
  t.rate_hz = 100.0;
  const Eigen::Index n = 800;
  t.time_s = Eigen::VectorXd::LinSpaced(n, 0.0, (n - 1) / t.rate_hz);
  t.angles_rad.resize(n, kChannels);
  const double w = 2 * kPi * 0.9;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int c = 0; c < kChannels; ++c) t.angles_rad(i, c) = 0.5 * std::sin(w * t.time_s(i) + c);
  }
  const Kinematics k = compute_kinematics(t);
  double worst[4] = {0, 0, 0, 0};
  for (Eigen::Index i = 100; i < n - 100; ++i) {
    for (int c = 0; c < kChannels; ++c) {
      const double p = w * t.time_s(i) + c;
      worst[0] = std::max(worst[0], std::fabs(k.angle_rad(i, c) - 0.5 * std::sin(p)) / 0.5);
      worst[1] = std::max(worst[1], std::fabs(k.velocity(i, c) - 0.5 * w * std::cos(p)) / (0.5 * w));
      worst[2] = std::max(worst[2], std::fabs(k.acceleration(i, c) + 0.5 * w * w * std::sin(p)) / (0.5 * w * w));
      worst[3] = std::max(worst[3], std::fabs(k.jerk(i, c) + 0.5 * w * w * w * std::cos(p)) / (0.5 * w * w * w));
    }
  }
  EXPECT_LT(worst[0], 0.01);
  EXPECT_LT(worst[1], 0.01);
  EXPECT_LT(worst[2], 0.01);
  EXPECT_LT(worst[3], 0.02);
}

// A trial of `seconds` with only events (segmentation does not look at angles).
Trial events_trial(std::vector<EventMark> events, double seconds = 20.0) {
  Trial t;
  t.rate_hz = 100.0;
  t.time_s = Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(seconds * 100) + 1, 0.0, seconds);
  t.angles_rad = ChannelMatrix::Zero(t.time_s.size(), kChannels);
  std::stable_sort(events.begin(), events.end(), [](const EventMark& a, const EventMark& b) { return a.time_s < b.time_s; });
  t.events = std::move(events);
  return t;
}

void add_stride(std::vector<EventMark>& ev, Leg leg, double ic, double T, bool ff_ho = true) {
  ev.push_back({ic, leg, GaitEvent::IC});
  if (ff_ho) {
    ev.push_back({ic + 0.1 * T, leg, GaitEvent::FF});
    ev.push_back({ic + 0.4 * T, leg, GaitEvent::HO});
  }
  ev.push_back({ic + 0.6 * T, leg, GaitEvent::TO});
}

TEST(Segmentation, NormalizesEventsOfEveryStride) {
  std::vector<EventMark> ev;
  for (int i = 0; i < 5; ++i) add_stride(ev, Leg::Left, 1.0 + 1.2 * i, 1.2);
  ev.push_back({7.0, Leg::Left, GaitEvent::IC});
  for (int i = 0; i < 3; ++i) add_stride(ev, Leg::Right, 1.6 + 1.0 * i, 1.0);
  ev.push_back({4.6, Leg::Right, GaitEvent::IC});
  SegmentationReport rep;
  const auto strides = segment_strides(events_trial(ev), 7, StrideConfig{}, rep);
  EXPECT_EQ(rep.candidates, 8);
  EXPECT_EQ(rep.used, 8);
  EXPECT_TRUE(rep.rejected.empty());
  ASSERT_EQ(strides.size(), 8u);
  EXPECT_EQ(strides[0].leg, Leg::Left);
  EXPECT_EQ(strides[5].leg, Leg::Right);
  EXPECT_EQ(strides[3].trial_index, 7u);
  EXPECT_NEAR(strides[2].t_start_s, 3.4, 1e-12);
  EXPECT_NEAR(strides[2].stride_time_s(), 1.2, 1e-12);
  for (const auto& s : strides) {
    EXPECT_NEAR(*s.s_ff, 0.1, 1e-9);
    EXPECT_NEAR(*s.s_ho, 0.4, 1e-9);
    EXPECT_NEAR(*s.s_to, 0.6, 1e-9);
  }
}

TEST(Segmentation, CountsEveryRejectionReason) {
  std::vector<EventMark> ev;
  add_stride(ev, Leg::Left, 1.0, 1.0);                  // good
  add_stride(ev, Leg::Left, 2.0, 0.4);                  // 0.4 s: too short
  add_stride(ev, Leg::Left, 2.4, 3.0);                  // 3.0 s: too long
  add_stride(ev, Leg::Left, 5.4, 1.0);                  // duplicate HO
  ev.push_back({5.4 + 0.45, Leg::Left, GaitEvent::HO});
  ev.push_back({6.4, Leg::Left, GaitEvent::IC});        // out of order: HO before FF
  ev.push_back({6.5, Leg::Left, GaitEvent::HO});
  ev.push_back({6.7, Leg::Left, GaitEvent::FF});
  ev.push_back({7.0, Leg::Left, GaitEvent::TO});
  ev.push_back({7.4, Leg::Left, GaitEvent::IC});        // TO missing while the trial has TOs
  ev.push_back({7.5, Leg::Left, GaitEvent::FF});
  ev.push_back({7.8, Leg::Left, GaitEvent::HO});
  add_stride(ev, Leg::Left, 8.4, 1.1);                  // good
  ev.push_back({9.5, Leg::Left, GaitEvent::IC});
  add_stride(ev, Leg::Right, 1.5, 1.0);                 // TO at the same time as HO: out of order
  ev.back().time_s = 1.5 + 0.4;
  ev.push_back({2.5, Leg::Right, GaitEvent::IC});
  SegmentationReport rep;
  StrideConfig limits;
  limits.max_stride_s = 2.5;  // the 3.0 s stride is then too long
  const auto strides = segment_strides(events_trial(ev), 0, limits, rep);
  EXPECT_EQ(rep.candidates, 8);
  EXPECT_EQ(rep.used, 2);
  EXPECT_EQ(rep.rejected[kRejectStrideTime], 2);
  EXPECT_EQ(rep.rejected[kRejectDuplicateEvent], 1);
  EXPECT_EQ(rep.rejected[kRejectEventOrder], 2);
  EXPECT_EQ(rep.rejected[kRejectMissingEvent], 1);
  EXPECT_EQ(rep.used + rep.rejected_total(), rep.candidates);
  ASSERT_EQ(strides.size(), 2u);
  EXPECT_NEAR(strides[1].t_start_s, 8.4, 1e-12);

  StrideConfig lenient;
  lenient.reject_missing_events = false;
  lenient.max_stride_s = 3.5;
  SegmentationReport rep2;
  const auto more = segment_strides(events_trial(ev), 0, lenient, rep2);
  EXPECT_EQ(rep2.used, 4);  // the long one and the one without TO
  EXPECT_FALSE(more[2].s_to.has_value());
}

TEST(Segmentation, IcToOnlyDataKeepsItsStrides) {
  std::vector<EventMark> ev;
  for (int i = 0; i < 4; ++i) add_stride(ev, Leg::Right, 1.0 + i, 1.0, /*ff_ho=*/false);
  ev.push_back({5.0, Leg::Right, GaitEvent::IC});
  SegmentationReport rep;
  const auto strides = segment_strides(events_trial(ev), 0, StrideConfig{}, rep);
  ASSERT_EQ(strides.size(), 4u);
  EXPECT_FALSE(strides[0].s_ff.has_value());
  EXPECT_FALSE(strides[0].s_ho.has_value());
  EXPECT_NEAR(*strides[0].s_to, 0.6, 1e-9);
}

TEST(Segmentation, ReportsMergeAndBadConfigThrows) {
  SegmentationReport a;
  a.candidates = 3;
  a.used = 2;
  a.rejected[kRejectStrideTime] = 1;
  SegmentationReport b;
  b.candidates = 2;
  b.used = 0;
  b.rejected[kRejectStrideTime] = 1;
  b.rejected[kRejectEventOrder] = 1;
  a.merge(b);
  EXPECT_EQ(a.candidates, 5);
  EXPECT_EQ(a.used, 2);
  EXPECT_EQ(a.rejected[kRejectStrideTime], 2);
  EXPECT_EQ(a.rejected[kRejectEventOrder], 1);
  StrideConfig bad;
  bad.min_stride_s = bad.max_stride_s + 0.5;
  EXPECT_THROW(segment_strides(events_trial({}), 0, bad, a), std::invalid_argument);
}

// README: cmu-walk has 229 strides (L+R), wbds-treadmill 30; mean s_FF/HO/TO 0.133/0.426/0.646.
TEST(Segmentation, RealDataStrideCounts) {
  const std::filesystem::path shared = std::filesystem::path(GAITCAST_SHARED_DIR) / "data";
  if (!std::filesystem::is_directory(shared / "cmu-walk") || !std::filesystem::is_directory(shared / "wbds-treadmill")) {
    GTEST_SKIP() << "../shared/data not found: skipping real-data test";
  }
  const auto segment_all = [](const Dataset& ds, SegmentationReport& rep) {
    std::vector<Stride> all;
    for (std::size_t i = 0; i < ds.trials.size(); ++i) {
      const auto s = segment_strides(ds.trials[i], i, StrideConfig{}, rep);
      all.insert(all.end(), s.begin(), s.end());
      compute_kinematics(ds.trials[i]);  // every real trial filters without error
    }
    return all;
  };
  SegmentationReport cmu_rep;
  const auto cmu = segment_all(load_dataset({(shared / "cmu-walk").string()}), cmu_rep);
  EXPECT_EQ(cmu.size(), 229u);
  EXPECT_EQ(cmu_rep.candidates, 229);
  EXPECT_EQ(cmu_rep.rejected_total(), 0);
  double mean[3] = {0, 0, 0};
  for (const auto& s : cmu) {
    ASSERT_TRUE(s.s_ff && s.s_ho && s.s_to);
    mean[0] += *s.s_ff / cmu.size();
    mean[1] += *s.s_ho / cmu.size();
    mean[2] += *s.s_to / cmu.size();
  }
  EXPECT_NEAR(mean[0], 0.133, 0.001);
  EXPECT_NEAR(mean[1], 0.426, 0.001);
  EXPECT_NEAR(mean[2], 0.646, 0.001);

  SegmentationReport wbds_rep;
  EXPECT_EQ(segment_all(load_dataset({(shared / "wbds-treadmill").string()}), wbds_rep).size(), 30u);
  EXPECT_EQ(wbds_rep.rejected_total(), 0);
}

}  // namespace
}  // namespace gaitcast
