#pragma once
// The SensorFaults fixture of test_sensor_faults.cpp (that file's comment says what is tested):
// the real estimator fed by a JointInjector, watched by an Observer, and the recovery checks
// every fault test shares.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <thread>

#include "joint_injector.hpp"
#include "system_support.hpp"

namespace gaitcast::system_test {

constexpr double kPhaseTol = 0.03;
constexpr double kSpeedTol = 0.03;

inline double wrap(double d) { return d - std::floor(d + 0.5); }

struct Recovery {
  double seconds = HUGE_VAL;
  double strides = HUGE_VAL;
  int states_after = 0;
};

class SensorFaults : public ::testing::Test {
 protected:
  void start(int domain, const SynthConfig& walk = default_walk(), std::vector<std::string> estimator_args = {}) {
    launch_ = std::make_unique<Launcher>(domain, "faults");
    observer_ = std::make_unique<Observer>(domain);
    estimator_ = launch_->estimator(std::move(estimator_args));
    injector_ = std::make_unique<JointInjector>(observer_->participant(), "synth01", 1, walk);
    ASSERT_TRUE(injector_->wait_for_estimator(10s)) << estimator_->log();
    ASSERT_TRUE(observer_->wait_for_state_writer(10s));
    std::this_thread::sleep_for(200ms);
  }
  static SynthConfig default_walk() {
    SynthConfig w;
    w.duration_s = 60;
    w.noise_deg = 0.2;
    return w;
  }
  /// The estimator's count of half-cycle phase jumps (ServiceStatus detail), 0 when absent.
  std::uint64_t half_cycle_jumps() {
    auto s = observer_->status("estimator");
    if (!s) return 0;
    const std::string d = s->detail().to_string();
    const auto pos = d.find(" half-cycle phase jumps");
    if (pos == std::string::npos) return 0;
    const auto start = d.rfind(' ', pos - 1);
    return std::stoull(d.substr(start + 1, pos - start - 1));
  }
  void TearDown() override {
    if (!estimator_) return;
    // Only a swap of the legs may look like one (the other faults lock on at the right phase).
    if (!expect_half_cycle_jumps_) {
      EXPECT_EQ(half_cycle_jumps(), 0u) << observer_->status("estimator")->detail();
    }
    EXPECT_TRUE(estimator_->running()) << "the estimator died:\n" << estimator_->log();
    estimator_->signal(SIGTERM);
    EXPECT_EQ(estimator_->wait(10s), std::optional<int>(0)) << estimator_->log();
  }
  /// Publishes `count` samples at 100 Hz, each changed by `fault` (nothing published when it
  /// returns false).
  void publish_faulty(int count, const std::function<bool(msg::JointState&)>& fault) {
    for (int i = 0; i < count; ++i) {
      msg::JointState s = injector_->next();
      if (fault(s)) injector_->publish(s);
      std::this_thread::sleep_for(10ms);
    }
  }
  std::size_t states_after_seq(std::uint64_t seq) {
    std::size_t n = 0;
    for (const auto& s : observer_->states("synth01")) n += s.joint_seq() >= seq ? 1 : 0;
    return n;
  }
  /// Every state finite and inside the estimator's bounds (mhe defaults: v 0.4..1.5,
  /// phase offset 0.45..0.55, |x*| <= 5).
  void expect_finite_and_bounded() {
    const auto states = observer_->states("synth01");
    ASSERT_FALSE(states.empty());
    for (const auto& s : states) {
      ASSERT_TRUE(std::isfinite(s.v_hz()) && std::isfinite(s.s_l()) && std::isfinite(s.s_r()) &&
                  std::isfinite(s.nis()) && std::isfinite(s.v_std_hz()) && std::isfinite(s.s_l_std()))
          << "state " << s.seq();
      for (double c : s.covariance()) ASSERT_TRUE(std::isfinite(c)) << "state " << s.seq();
      if (!s.locked() && !s.bridging_gap()) continue;  // no estimate while initializing
      EXPECT_GE(s.v_hz(), 0.4 - 1e-9);
      EXPECT_LE(s.v_hz(), 1.5 + 1e-9);
      EXPECT_GE(s.phase_offset(), 0.45 - 1e-9);
      EXPECT_LE(s.phase_offset(), 0.55 + 1e-9);
      for (double x : s.x_star()) EXPECT_LE(std::abs(x), 5.0 + 1e-9);
    }
  }
  /// Time from the fault's end (the first good sample's joint_seq) until the estimator has
  /// tracked the truth for half a stride.
  Recovery recovery_after(std::uint64_t first_good_seq) {
    std::vector<std::pair<double, bool>> points;  // (walk time, ok)
    double t_end = 0;
    for (const auto& s : observer_->states("synth01")) {
      if (s.bridging_gap() || s.joint_seq() < first_good_seq) continue;
      const auto truth = injector_->truth_at(s.stamp_ns());
      const double t = injector_->walk_time(s.stamp_ns());
      if (s.joint_seq() == first_good_seq) t_end = t;
      const double pe = std::max(std::abs(wrap(s.s_l() - truth.s_l)), std::abs(wrap(s.s_r() - truth.s_r)));
      const double ve = truth.v_hz > 0 ? std::abs(s.v_hz() / truth.v_hz - 1.0) : HUGE_VAL;
      points.emplace_back(t, s.locked() && pe < kPhaseTol && ve < kSpeedTol);
      if (std::getenv("GAITCAST_FAULT_TRACE") && s.joint_seq() % 10 == 0)
        std::printf("TRACE t %.2f locked %d pe %.4f ve %.4f v %.4f vtrue %.4f nis/dof %.1f\n", t, s.locked(), pe, ve,
                    s.v_hz(), truth.v_hz, s.nis_window_per_dof());
    }
    std::sort(points.begin(), points.end());
    Recovery r;
    r.states_after = static_cast<int>(points.size());
    if (points.empty()) return r;
    if (t_end == 0) t_end = points.front().first;
    const auto truth_end = injector_->truth_at(injector_->last().stamp_ns());
    const double stride = truth_end.v_hz > 0 ? 1.0 / truth_end.v_hz : HUGE_VAL;
    for (std::size_t a = 0; a < points.size(); ++a) {
      if (!points[a].second) continue;
      bool held = true;
      std::size_t b = a;
      for (; b < points.size() && points[b].first < points[a].first + 0.5 * stride; ++b) held = held && points[b].second;
      if (held && b < points.size()) {
        r.seconds = std::max(0.0, points[a].first - t_end);
        r.strides = r.seconds / stride;
        break;
      }
    }
    return r;
  }
  struct Flags {
    int states = 0, nonconforming = 0, diverged = 0, reinitialized = 0, after_gap = 0, bridging = 0, unlocked = 0;
    double max_nis = 0, max_nis_window = 0;
  };
  /// Flags of the states whose joint_seq is in [from, to] (bridged ones by their time).
  Flags flags_between(std::uint64_t from, std::uint64_t to) {
    Flags f;
    for (const auto& s : observer_->states("synth01")) {
      if (s.joint_seq() < from || s.joint_seq() > to) continue;
      ++f.states;
      f.nonconforming += s.locked() && !s.conforming() ? 1 : 0;
      f.diverged += s.diverged() ? 1 : 0;
      f.reinitialized += s.reinitialized() ? 1 : 0;
      f.after_gap += s.after_gap() ? 1 : 0;
      f.bridging += s.bridging_gap() ? 1 : 0;
      f.unlocked += s.locked() ? 0 : 1;
      f.max_nis = std::max(f.max_nis, s.nis());
      f.max_nis_window = std::max(f.max_nis_window, s.nis_window_per_dof());
    }
    return f;
  }
  void report(const std::string& name, const Recovery& r, const Flags& f) {
    std::printf(
        "FAULT %-18s recovery %.2f s = %.2f strides (%d states after) | states %d: nonconforming %d, diverged %d, "
        "reinitialized %d, after_gap %d, bridging %d, unlocked %d, max nis %.0f, max nis/dof %.1f\n",
        name.c_str(), r.seconds, r.strides, r.states_after, f.states, f.nonconforming, f.diverged, f.reinitialized,
        f.after_gap, f.bridging, f.unlocked, f.max_nis, f.max_nis_window);
    RecordProperty(name + "_recovery_s", std::to_string(r.seconds));
    RecordProperty(name + "_recovery_strides", std::to_string(r.strides));
    EXPECT_LT(r.strides, 2.0) << name << ": re-lock within two strides after the fault ended";
  }
  /// Phase error before the fault (sanity: it was tracking).
  void expect_tracking_before(std::uint64_t fault_seq) {
    int ok = 0;
    for (const auto& s : observer_->states("synth01")) {
      if (s.bridging_gap() || !s.locked() || s.joint_seq() + 100 < fault_seq || s.joint_seq() >= fault_seq) continue;
      const auto truth = injector_->truth_at(s.stamp_ns());
      ok += std::abs(wrap(s.s_l() - truth.s_l)) < kPhaseTol ? 1 : 0;
    }
    EXPECT_GE(ok, 80) << "tracking in the second before the fault";
  }

  std::unique_ptr<Launcher> launch_;
  std::unique_ptr<Observer> observer_;
  std::unique_ptr<Process> estimator_;
  std::unique_ptr<JointInjector> injector_;
  bool expect_half_cycle_jumps_ = false;
};

}  // namespace gaitcast::system_test
