// DashboardStore without DDS: samples in, panel JSON out (services/dashboard, docs/method.md G52).
#include <gtest/gtest.h>

#include <cmath>

#include "svc/conversions.hpp"
#include "dashboard/dashboard_store.hpp"
#include "model_fixture.hpp"

namespace gaitcast::dashboard {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

svc::LoadedModel loaded() {
  svc::LoadedModel m;
  m.model = std::make_shared<GaitModel>(testing::make_random_model(3, 4, 7));
  m.id = "sha256:test";
  return m;
}

msg::GaitState state(const svc::LoadedModel& m, const std::string& id, std::int64_t stamp_ns, bool tracking = true) {
  GaitEstimate est;
  const int n = state_size(m.model->modes());
  est.x = Eigen::VectorXd::Zero(n);
  est.x(kIdxV) = 0.9;
  est.x(kIdxSl) = 3.25;
  est.x(kIdxDs) = 0.5;
  est.P = Eigen::MatrixXd::Identity(n, n) * 1e-4;
  est.mode = tracking ? EstimatorMode::Tracking : EstimatorMode::Initializing;
  est.status = SolverStatus::Success;
  Vector6 angle;
  angle << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  svc::StateMeta meta;
  meta.seq = 1;
  meta.stamp_ns = stamp_ns;
  msg::GaitState out;
  svc::to_msg(est, angle, 0x3f, meta, out);
  out.subject_id(id);
  out.model_id(m.id);
  return out;
}

/// A state whose carried angles (the JointState the estimator used, G53) are all angle_rad.
msg::GaitState state_with_angles(const svc::LoadedModel& m, const std::string& id, std::int64_t stamp_ns,
                                 double angle_rad, bool bridging = false) {
  msg::GaitState s = state(m, id, stamp_ns);
  for (int c = 0; c < 6; ++c) s.angle_rad()[c] = angle_rad;
  s.bridging_gap(bridging);
  return s;
}

TEST(DashboardStore, AnglesOfBridgedStatesAreNotDrawnAsMeasured) {
  const svc::LoadedModel m = loaded();
  DashboardStore store(m, {}, {});
  const std::int64_t t0 = 100 * kS, now = 200 * kS;
  for (int k = 0; k < 50; ++k) store.add(state_with_angles(m, "a", t0 + k * 10'000'000, 0.2, k >= 25), now);
  const nlohmann::json p = store.subject("a", now);
  ASSERT_FALSE(p.is_null());
  // Only the 25 measured ones (0 .. 240 ms), at 50 Hz: 13 points, none from the bridged half.
  const auto& mt = p["measured"]["t_s"];
  ASSERT_EQ(mt.size(), 13u);
  EXPECT_NEAR(mt.back().get<double>(), -0.25, 1e-9);  // relative to the newest state (490 ms)
}

TEST(DashboardStore, UnknownSubjectIsNull) {
  DashboardStore store(loaded(), {}, {});
  EXPECT_TRUE(store.subject("nobody", kS).is_null());
  EXPECT_EQ(store.subjects(kS)["count"], 0);
}

TEST(DashboardStore, PanelHasPredictionAndTheLastSecondOfMeasuredAngles) {
  const svc::LoadedModel m = loaded();
  DashboardStore store(m, {}, {});
  const std::int64_t t0 = 100 * kS, now = 200 * kS;
  for (int k = 0; k < 150; ++k) {
    store.add(state_with_angles(m, "a", t0 + k * 10'000'000, 0.01 * k), now);
    if (k == 120) store.add(state_with_angles(m, "a", t0 + 119 * 10'000'000, 9.0), now);  // late duplicate: not drawn
  }
  const std::int64_t stamp = t0 + 150 * 10'000'000;
  store.add(state(m, "a", stamp), now);  // angles 0.1 .. 0.6 rad (< 100 deg)
  const nlohmann::json p = store.subject("a", now + kS / 10);
  ASSERT_FALSE(p.is_null());
  EXPECT_TRUE(p["state"]["locked"].get<bool>());
  EXPECT_TRUE(p["state"]["model_match"].get<bool>());
  const auto& mt = p["measured"]["t_s"];
  ASSERT_EQ(mt.size(), 51u);  // 50 Hz over [-1, 0] s
  EXPECT_NEAR(mt.front().get<double>(), -1.0, 1e-9);
  EXPECT_NEAR(mt.back().get<double>(), 0.0, 1e-9);
  for (std::size_t i = 1; i < mt.size(); ++i) EXPECT_GT(mt[i].get<double>(), mt[i - 1].get<double>());
  for (const auto& v : p["measured"]["deg"][0]) EXPECT_LT(v.get<double>(), 100.0);  // not the 9 rad sample
  const auto& pr = p["predicted"];
  ASSERT_EQ(pr["t_s"].size(), 41u);
  for (int c = 0; c < 6; ++c) {
    // At h = 0 the trajectory passes through the state's angle (eq. 32-34's integration constant),
    // at the plotted resolution of 0.01 deg (G54).
    EXPECT_NEAR(pr["deg"][c][20].get<double>(), (0.1 * (c + 1)) * 57.29577951308232, 0.005);
    EXPECT_GT(pr["std_deg"][c][40].get<double>(), 0.0);
    EXPECT_GT(pr["std_deg"][c][0].get<double>(), 0.0);
  }
}

/// Plotted angles and times are sent at 0.01 deg and 1 ms (G54), so the frame stays small.
TEST(DashboardStore, PlottedValuesAtDisplayResolution) {
  const svc::LoadedModel m = loaded();
  DashboardStore store(m, {}, {});
  const std::int64_t t0 = 100 * kS;
  for (int k = 0; k < 60; ++k) store.add(state_with_angles(m, "a", t0 + k * 10'000'000 + 1234, 0.0123457 * k), t0);
  const nlohmann::json p = store.subject("a", t0);
  ASSERT_FALSE(p["predicted"].is_null());
  auto on_grid = [](const nlohmann::json& v, double step) {
    const double q = v.get<double>() / step;
    return std::abs(q - std::round(q)) < 1e-6;
  };
  std::size_t checked = 0;
  for (const char* key : {"deg", "std_deg"}) {
    for (const auto& channel : p["predicted"][key]) {
      for (const auto& v : channel) checked += on_grid(v, 0.01) ? 1 : (ADD_FAILURE() << key << " " << v, 0);
    }
  }
  for (const auto& channel : p["measured"]["deg"]) {
    for (const auto& v : channel) checked += on_grid(v, 0.01) ? 1 : (ADD_FAILURE() << "measured " << v, 0);
  }
  for (const auto& v : p["predicted"]["t_s"]) EXPECT_TRUE(on_grid(v, 0.001)) << v;
  EXPECT_EQ(checked, 2u * 6 * 41 + 6 * p["measured"]["t_s"].size());
}

/// Phases, countdowns with their sigma and the lock come from the GaitEvents as received.
TEST(DashboardStore, CountdownsAndPhasesOfBothLegsAsReceived) {
  DashboardStore store(loaded(), {}, {});
  msg::GaitEvents e;
  e.subject_id("a");
  e.locked(true);
  for (int leg = 0; leg < 2; ++leg) {
    e.legs()[leg].phase(0.25 + 0.5 * leg);
    for (int k = 0; k < 4; ++k) {
      msg::EventPrediction& ep = e.legs()[leg].events()[k];
      ep.available(k != 1);
      ep.time_to_next_s(0.1 * (k + 1) + leg);
      ep.time_to_next_std_s(0.01 * (k + 1) + 0.1 * leg);
    }
  }
  store.add(e, kS);
  const nlohmann::json p = store.subject("a", kS);
  ASSERT_FALSE(p.is_null());
  EXPECT_TRUE(p["events_locked"].get<bool>());
  const char* names[] = {"IC", "FF", "HO", "TO"};
  for (int leg = 0; leg < 2; ++leg) {
    const auto& l = p["legs"][leg];
    EXPECT_EQ(l["name"], leg == 0 ? "left" : "right");
    EXPECT_DOUBLE_EQ(l["phase"].get<double>(), 0.25 + 0.5 * leg);
    for (int k = 0; k < 4; ++k) {
      const auto& ev = l["events"][names[k]];
      EXPECT_EQ(ev["available"].get<bool>(), k != 1);
      EXPECT_DOUBLE_EQ(ev["time_to_next_s"].get<double>(), 0.1 * (k + 1) + leg);
      EXPECT_DOUBLE_EQ(ev["std_s"].get<double>(), 0.01 * (k + 1) + 0.1 * leg);
    }
  }
}

TEST(DashboardStore, NoPredictionFromAnotherModelOrAnUnusableState) {
  const svc::LoadedModel m = loaded();
  DashboardStore store(m, {}, {});
  msg::GaitState other = state(m, "a", kS);
  other.model_id("sha256:other");
  store.add(std::move(other), kS);
  store.add(state(m, "b", kS, false), kS);
  EXPECT_TRUE(store.subject("a", kS)["predicted"].is_null());
  EXPECT_FALSE(store.subject("a", kS)["state"]["model_match"].get<bool>());
  EXPECT_TRUE(store.subject("b", kS)["predicted"].is_null());
}

TEST(DashboardStore, SubjectLimitAndTimeout) {
  const svc::LoadedModel m = loaded();
  StoreLimits limits;
  limits.max_subjects = 1;
  limits.subject_timeout_ns = 2 * kS;
  DashboardStore store(m, {}, limits);
  store.add(state(m, "a", kS), kS);
  store.add(state(m, "b", kS), kS);
  EXPECT_EQ(store.subjects(kS)["count"], 1);
  EXPECT_EQ(store.rejected_subjects(), 1u);
  EXPECT_EQ(store.subjects(2 * kS)["count"], 1);
  EXPECT_EQ(store.subjects(4 * kS)["count"], 0);  // silent for more than 2 s: forgotten
}

}  // namespace
}  // namespace gaitcast::dashboard
