// Sensed gait events (docs/method.md G8, G9): the screening verdicts, the bounded timing offsets,
// and the simulated foot sensor's causality and rates. DDS-free, no ../shared.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "data/event_sensor_sim.hpp"
#include "estimation/sensed_events.hpp"

namespace gaitcast {
namespace {

TEST(SensedEvents, EveryScreeningVerdict) {
  SensedEventConfig cfg;
  SensedEventTracker tr(cfg);
  const double v = 1.0;  // 1 s strides
  EXPECT_EQ(tr.screen({1.0, Leg::Left, GaitEvent::IC}, 1.0, v), EventVerdict::Accepted);
  tr.accept({1.0, Leg::Left, GaitEvent::IC}, 0.0);
  EXPECT_EQ(tr.screen({1.01, Leg::Left, GaitEvent::IC}, 1.1, v), EventVerdict::Duplicate);
  EXPECT_EQ(tr.screen({0.9, Leg::Left, GaitEvent::IC}, 1.1, v), EventVerdict::OutOfOrder);
  EXPECT_EQ(tr.screen({1.3, Leg::Left, GaitEvent::IC}, 1.3, v), EventVerdict::Implausible);  // 0.3 cycles later
  EXPECT_EQ(tr.screen({2.0, Leg::Left, GaitEvent::IC}, 2.0, v), EventVerdict::Accepted);
  EXPECT_EQ(tr.screen({1.3, Leg::Right, GaitEvent::IC}, 1.3, v), EventVerdict::Accepted);  // the other leg
  EXPECT_EQ(tr.screen({1.3, Leg::Left, GaitEvent::TO}, 1.3, v), EventVerdict::Accepted);   // another kind
  EXPECT_EQ(tr.screen({NAN, Leg::Left, GaitEvent::TO}, 1.3, v), EventVerdict::NonFinite);
  EXPECT_EQ(tr.screen({1.3, Leg::Left, GaitEvent::TO, NAN}, 1.3, v), EventVerdict::NonFinite);
  EXPECT_EQ(tr.screen({1.3, Leg::Left, GaitEvent::TO, 0.0}, 1.3, v), EventVerdict::Implausible);
  EXPECT_EQ(tr.screen({1.3, Leg::Left, GaitEvent::TO, 1.5}, 1.3, v), EventVerdict::Implausible);
  EXPECT_EQ(tr.screen({1.0, Leg::Left, GaitEvent::TO}, 1.0 + cfg.max_age_s + 0.01, v), EventVerdict::Late);
  EXPECT_EQ(tr.screen({2.0, Leg::Left, GaitEvent::TO}, 2.0 - cfg.max_lead_s - 0.01, v), EventVerdict::Implausible);
}

TEST(SensedEvents, OffsetsFollowTheResidualWithinTheirBound) {
  SensedEventConfig cfg;
  SensedEventTracker tr(cfg);
  for (int k = 0; k < 40; ++k) tr.accept({1.0 + k, Leg::Right, GaitEvent::TO}, 0.04);
  EXPECT_NEAR(tr.offset(Leg::Right, GaitEvent::TO), 0.04, 1e-3);
  EXPECT_EQ(tr.offset(Leg::Left, GaitEvent::TO), 0.0);  // per leg
  for (int k = 0; k < 40; ++k) tr.accept({50.0 + k, Leg::Left, GaitEvent::IC}, -0.45);
  EXPECT_DOUBLE_EQ(tr.offset(Leg::Left, GaitEvent::IC), -cfg.timing_max_cycles);
  tr.restart();  // a re-initialization keeps the subject's timing, forgets the order history
  EXPECT_NEAR(tr.offset(Leg::Right, GaitEvent::TO), 0.04, 1e-3);
  EXPECT_TRUE(std::isnan(tr.last_time(Leg::Left, GaitEvent::IC)));
  tr.reset();  // a new subject
  EXPECT_EQ(tr.offset(Leg::Right, GaitEvent::TO), 0.0);
  EXPECT_EQ(tr.used(), 0u);
}

TEST(SensedEvents, ConfigIsValidated) {
  SensedEventConfig cfg;
  cfg.gate_sigmas = 0.0;
  EXPECT_THROW(validate(cfg), std::invalid_argument);
  cfg = {};
  cfg.timing_max_cycles = 0.9;
  EXPECT_THROW(validate(cfg), std::invalid_argument);
  EXPECT_NO_THROW(validate(SensedEventConfig{}));
}

std::vector<EventMark> regular_events(double T, int strides) {
  std::vector<EventMark> ev;
  for (int k = 0; k < strides; ++k) {
    for (Leg leg : {Leg::Left, Leg::Right}) {
      const double t0 = k * T + (leg == Leg::Right ? 0.5 * T : 0.0) + 0.1;
      ev.push_back({t0, leg, GaitEvent::IC});
      ev.push_back({t0 + 0.12 * T, leg, GaitEvent::FF});
      ev.push_back({t0 + 0.62 * T, leg, GaitEvent::TO});
    }
  }
  std::sort(ev.begin(), ev.end(), [](const EventMark& a, const EventMark& b) { return a.time_s < b.time_s; });
  return ev;
}

TEST(EventSensorSim, StrictlyCausalWithTheRequestedKindsAndRates) {
  const auto rec = regular_events(1.0, 200);
  EventSensorConfig cfg;
  cfg.events = parse_event_kinds("IC,TO");
  cfg.delay_s = 0.010;
  cfg.jitter_s = 0.005;
  const auto out = simulate_event_sensor(rec, 0.0, 400.0, cfg, 3);
  ASSERT_EQ(out.size(), 800u);  // every IC and TO of both legs, nothing else
  double jitter_sq = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const SensedEvent& s = out[i];
    EXPECT_NE(s.mark.event, GaitEvent::FF);
    EXPECT_GE(s.arrival_s, s.mark.time_s);  // never before its own stamp
    if (i > 0) {
      EXPECT_GE(s.arrival_s, out[i - 1].arrival_s);
    }
    // The matching recorded event: arrival is its time + delay (or the later stamp).
    const double k = std::round((s.mark.time_s - 0.1) / 0.5);
    const double t_true = 0.1 + 0.5 * k + (s.mark.event == GaitEvent::TO ? 0.62 : 0.0);
    const double err = s.mark.time_s - (std::abs(s.mark.time_s - t_true) < 0.1 ? t_true : t_true - 0.5);
    EXPECT_LE(std::abs(err), 3 * cfg.jitter_s + 1e-9);
    jitter_sq += err * err;
  }
  EXPECT_NEAR(std::sqrt(jitter_sq / out.size()), cfg.jitter_s, 0.0015);

  cfg.miss = 0.25;
  cfg.false_rate_hz = 0.5;
  const auto lossy = simulate_event_sensor(rec, 0.0, 400.0, cfg, 3);
  int real = 0, spurious = 0;
  for (const SensedEvent& s : lossy) (s.spurious ? spurious : real)++;
  EXPECT_NEAR(real, 600, 60);      // 800 x 0.75
  EXPECT_NEAR(spurious, 400, 60);  // 0.5 Hz x 400 s x 2 legs
  // Reproducible per stream, independent across streams.
  EXPECT_EQ(simulate_event_sensor(rec, 0.0, 400.0, cfg, 3).size(), lossy.size());
  EXPECT_NE(simulate_event_sensor(rec, 0.0, 400.0, cfg, 4)[0].mark.time_s, lossy[0].mark.time_s);
}

TEST(EventSensorSim, BadSettingsAreRefused) {
  EXPECT_THROW(parse_event_kinds("IC,XX"), std::invalid_argument);
  EXPECT_THROW(parse_event_kinds("IC,IC"), std::invalid_argument);
  EXPECT_THROW(parse_event_kinds(""), std::invalid_argument);
  EventSensorConfig cfg;
  cfg.events = {GaitEvent::IC};
  cfg.miss = 1.0;
  EXPECT_THROW(validate(cfg), std::invalid_argument);
  cfg.miss = 0.0;
  cfg.delay_s = -0.01;
  EXPECT_THROW(validate(cfg), std::invalid_argument);
  cfg.delay_s = NAN;
  EXPECT_THROW(validate(cfg), std::invalid_argument);
  EXPECT_TRUE(simulate_event_sensor(regular_events(1.0, 5), 0.0, 10.0, EventSensorConfig{}, 0).empty());
}

}  // namespace
}  // namespace gaitcast

namespace gaitcast {
namespace {

/// G13: the model's forecast nearest the lead is scored when the event comes; three such errors
/// give the subject's bias and spread. G11: an interval spanning a missed IC is no stride.
TEST(SensedEvents, ForecastErrorsAndStrideIntervals) {
  SensedEventTracker tr(SensedEventConfig{});
  const double v = 1.0;
  for (int k = 0; k < 6; ++k) {
    const double t_ic = 10.0 + k;  // 1 s strides
    // Forecasts 0.3, 0.2 and 0.15 s ahead of an IC the model places 40 ms late (+-10 ms).
    const double late = 0.040 + (k % 2 ? 0.010 : -0.010);
    for (double lead : {0.3, 0.2, 0.15}) tr.note_forecast(Leg::Left, GaitEvent::IC, t_ic - lead, lead + late);
    if (k == 2) {
      EXPECT_TRUE(std::isnan(tr.timing(Leg::Left).forecast_bias_s[0]));  // two errors only
    }
    if (k == 4) continue;  // the sensor misses this IC
    tr.accept({t_ic, Leg::Left, GaitEvent::IC}, 0.0, v);
  }
  const SensedTiming t = tr.timing(Leg::Left);
  EXPECT_NEAR(t.forecast_bias_s[0], 0.040, 0.006);
  EXPECT_NEAR(t.forecast_sd_s[0], 0.010, 0.004);
  EXPECT_TRUE(std::isnan(t.forecast_bias_s[3]));  // no TO forecast was scored
  EXPECT_NEAR(t.stride_s, 1.0, 1e-9);  // the 2 s interval across the missed IC is left out
  EXPECT_TRUE(std::isnan(tr.timing(Leg::Right).stride_s));
  tr.reset();
  EXPECT_TRUE(std::isnan(tr.timing(Leg::Left).forecast_bias_s[0]));
}

/// G11a: 1.96 stride_std_s is a 95 % interval for the next stride about stride_s (the mean of the
/// last 3), from 5 normal intervals; the intervals' own spread would cover about 0.85.
TEST(SensedEvents, TheSensedStrideSpreadIsANinetyFivePercentPredictionInterval) {
  std::mt19937 rng(7);
  std::normal_distribution<double> stride(1.0, 0.05);
  SensedEventTracker tr(SensedEventConfig{});
  int inside = 0;
  constexpr int kRuns = 4000;
  for (int r = 0; r < kRuns; ++r) {
    tr.reset();
    double t = 10.0;
    tr.accept({t, Leg::Left, GaitEvent::IC}, 0.0, 1.0);
    for (int k = 0; k < 5; ++k) tr.accept({t += stride(rng), Leg::Left, GaitEvent::IC}, 0.0, 1.0);
    const SensedTiming st = tr.timing(Leg::Left);
    ASSERT_TRUE(std::isfinite(st.stride_s) && std::isfinite(st.stride_std_s));
    inside += std::abs(stride(rng) - st.stride_s) <= 1.96 * st.stride_std_s;
  }
  EXPECT_NEAR(static_cast<double>(inside) / kRuns, 0.95, 0.02);
}

/// G13 shrinkage: a 2 ms bias under +-10 ms of sensor and model scatter is within its own
/// standard error (4 ms over 6 errors) and mostly removed.
TEST(SensedEvents, ABiasWithinItsStandardErrorIsShrunkTowardZero) {
  SensedEventTracker tr(SensedEventConfig{});
  for (int k = 0; k < 6; ++k) {
    const double t_ic = 10.0 + k;
    tr.note_forecast(Leg::Left, GaitEvent::IC, t_ic - 0.2, 0.2 + 0.002 + (k % 2 ? 0.010 : -0.010));
    tr.accept({t_ic, Leg::Left, GaitEvent::IC}, 0.0, 1.0);
  }
  const SensedTiming t = tr.timing(Leg::Left);
  EXPECT_GT(t.forecast_bias_s[0], 0.0);
  EXPECT_LT(t.forecast_bias_s[0], 0.001);  // the raw mean is 0.002
  // The spread is the model's: the sensor's own 5 ms (sensor_sd_s) is removed in quadrature.
  EXPECT_NEAR(t.forecast_sd_s[0], std::sqrt(0.010 * 0.010 - 0.005 * 0.005), 0.001);
}

/// G15: refused events that agree (a lab's heel-off 0.2 cycles early) re-base the kind's offset,
/// beyond G9's bound; refused events scattered over the stride (false ones) do not.
TEST(SensedEvents, AgreeingRefusedEventsAreTheSensorsDefinition) {
  SensedEventConfig cfg;
  SensedEventTracker tr(cfg);
  const Leg L = Leg::Left;
  EXPECT_FALSE(tr.refuse({10.0, L, GaitEvent::HO}, -0.21));
  EXPECT_FALSE(tr.refuse({11.0, L, GaitEvent::HO}, -0.19));
  EXPECT_TRUE(tr.refuse({12.0, L, GaitEvent::HO}, -0.20));
  EXPECT_NEAR(tr.offset(L, GaitEvent::HO), -0.20, 1e-9);
  EXPECT_TRUE(tr.has_sensed(L, GaitEvent::HO));
  EXPECT_TRUE(tr.redefined(L, GaitEvent::HO));
  EXPECT_FALSE(tr.redefined(L, GaitEvent::FF));
  // G9 then follows this subject around the new centre, bounded by timing_max_cycles about it.
  for (int k = 0; k < 40; ++k) tr.accept({13.0 + k, L, GaitEvent::HO}, -0.25);
  EXPECT_NEAR(tr.offset(L, GaitEvent::HO), -0.25, 1e-3);
  for (int k = 0; k < 40; ++k) tr.accept({60.0 + k, L, GaitEvent::HO}, 0.45);  // 0.65 past the centre: -0.35
  EXPECT_NEAR(tr.offset(L, GaitEvent::HO), -0.20 - cfg.timing_max_cycles, 1e-9);
  // One sensor, one definition: the right foot was re-based too; G9 then adapts each leg alone.
  EXPECT_TRUE(tr.redefined(Leg::Right, GaitEvent::HO));
  EXPECT_NEAR(tr.offset(Leg::Right, GaitEvent::HO), -0.20, 1e-9);
  // Across the wrap: -0.48 and 0.47 are 0.05 cycles apart.
  EXPECT_FALSE(tr.refuse({1.0, Leg::Right, GaitEvent::FF}, -0.48));
  EXPECT_FALSE(tr.refuse({2.0, Leg::Right, GaitEvent::FF}, 0.47));
  EXPECT_TRUE(tr.refuse({3.0, Leg::Right, GaitEvent::FF}, 0.49));
  EXPECT_NEAR(tr.offset(Leg::Right, GaitEvent::FF), 0.4933, 1e-3);
  tr.reset();
  EXPECT_EQ(tr.offset(L, GaitEvent::HO), 0.0);
  EXPECT_FALSE(tr.redefined(L, GaitEvent::HO));
  // IC is the phase origin (eq. 35) and TO ends the load: however they agree, never re-based.
  for (int k = 0; k < 4; ++k) EXPECT_FALSE(tr.refuse({1.0 + k, L, GaitEvent::TO}, 0.2));
  // False events fall anywhere: no three in a row agree, so nothing moves.
  for (double r : {0.3, -0.1, 0.15, -0.35, 0.05, 0.4, -0.2}) EXPECT_FALSE(tr.refuse({1.0, L, GaitEvent::FF}, r));
  EXPECT_EQ(tr.offset(L, GaitEvent::FF), 0.0);
  // A used event in between breaks the run: the refused ones were the exception.
  EXPECT_FALSE(tr.refuse({1.0, L, GaitEvent::HO}, 0.2));
  EXPECT_FALSE(tr.refuse({2.0, L, GaitEvent::HO}, 0.2));
  tr.accept({3.0, L, GaitEvent::HO}, 0.0, 1.0);
  EXPECT_FALSE(tr.refuse({4.0, L, GaitEvent::HO}, 0.2));
  EXPECT_NEAR(tr.offset(L, GaitEvent::HO), 0.0, 1e-12);
}

}  // namespace
}  // namespace gaitcast
