// gaitcast-bench: per-step cost of estimate + predict on a synthetic walk at 100 Hz.
// BM_Step/<formulation>/m:<m>/N:<N> reports, besides Google Benchmark's mean, the per-step
// percentiles p50_us, p99_us and max_us (user counters), measured around every single step.
// BM_Trajectory/<predict|predict_angles>: the dashboard's trajectory of one estimate (G52, G54),
// 41 horizons in [-1, 1] s, with the same percentiles per trajectory.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "data/causal_differentiator.hpp"
#include "data/synth.hpp"
#include "estimation/estimator.hpp"
#include "estimation/predictor.hpp"
#include "learning/training.hpp"
#include "validation/statistics.hpp"

namespace gaitcast {
namespace {

/// Training set and test walk are shared by all benchmarks (built once).
struct Fixture {
  Dataset train;
  std::vector<VelocitySample> walk;  // 300 s at 100 Hz, causal velocities
  std::vector<Vector6> angles;
  std::map<int, std::shared_ptr<const GaitModel>> models;

  Fixture() {
    for (int i = 1; i <= 8; ++i) {
      SynthConfig c;
      c.duration_s = 60;
      c.seed = 100 + static_cast<std::uint64_t>(i);
      train.trials.push_back(synthesize_walk(random_subject("bench" + std::to_string(i), 7), c).trial);
    }
    SynthConfig c;
    c.duration_s = 300;
    c.seed = 5;
    const SynthTrial test = synthesize_walk(random_subject("benchtest", 99), c);
    CausalDifferentiator6 diff(test.trial.rate_hz);
    for (Eigen::Index i = 0; i < test.trial.samples(); ++i) {
      VelocitySample s;
      s.t_s = test.trial.time_s(i) - diff.group_delay_s();
      Vector6 a = test.trial.angles_rad.row(i).transpose();
      diff.step(a.data(), s.z.data());
      walk.push_back(s);
      angles.push_back(a);
    }
  }

  std::shared_ptr<const GaitModel> model(int m) {
    auto it = models.find(m);
    if (it != models.end()) return it->second;
    TrainingConfig tc;
    tc.modes = m;
    auto ptr = std::make_shared<const GaitModel>(train_model(train, tc));
    models[m] = ptr;
    return ptr;
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

double percentile(const std::vector<double>& v, double p) { return v.empty() ? 0.0 : validation::quantile(v, p); }

void BM_Step(benchmark::State& state, MheFormulation formulation, int m, int N) {
  Fixture& f = fixture();
  EstimatorConfig cfg;
  cfg.formulation = formulation;
  cfg.window = N;
  auto model = f.model(m);
  GaitEstimator est(model, cfg);
  Predictor pred(*model);
  HorizonPrediction hp;
  EventPrediction ep;
  // Warm up: lock on (start-up at 0.6 s) and fill the window: 2 s, or 1 s for the full
  // formulation, whose steps at N = 20 take seconds (still >= 2 windows of tracking).
  const std::size_t warm = formulation == MheFormulation::Full ? 100 : 200;
  std::size_t i = 0;
  for (; i < warm; ++i) est.step(f.walk[i]);
  std::vector<double> us;
  us.reserve(100000);
  double evaluations = 0.0;
  double t_offset = 0.0;
  const double span = f.walk.back().t_s - f.walk[warm].t_s + 0.01;
  for (auto _ : state) {
    if (i == f.walk.size()) {  // wrap around, keeping time increasing
      i = warm;
      t_offset += span;
    }
    VelocitySample s = f.walk[i];
    s.t_s += t_offset;
    const auto t0 = std::chrono::steady_clock::now();
    est.step(s);
    const GaitEstimate& e = est.estimate();
    const double T = 1.0 / e.v();
    for (double frac : {0.1, 0.5, 1.0}) pred.predict(e, f.angles[i], frac * T, hp);
    pred.predict_events(e, ep);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(hp);
    benchmark::DoNotOptimize(ep);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    evaluations += e.evaluations;
    ++i;
  }
  state.counters["p50_us"] = percentile(us, 0.50);
  state.counters["p99_us"] = percentile(us, 0.99);
  state.counters["max_us"] = percentile(us, 1.0);
  state.counters["evals"] = us.empty() ? 0.0 : evaluations / static_cast<double>(us.size());
  state.counters["locked"] = est.estimate().locked() ? 1 : 0;
  state.counters["reinit"] = static_cast<double>(est.estimate().reinitializations);
  state.counters["vars"] = formulation == MheFormulation::Full ? (N + 1) * (m + 3) : m + 3;
}

void BM_Trajectory(benchmark::State& state, bool angles_only) {
  Fixture& f = fixture();
  auto model = f.model(10);
  GaitEstimator est(model, EstimatorConfig{});
  const Predictor pred(*model);
  std::size_t i = 0;
  for (; i < 200; ++i) est.step(f.walk[i]);
  const GaitEstimate& e = est.estimate();
  HorizonPrediction hp;
  std::array<SignalPrediction, kChannels> angles;
  std::vector<double> us;
  us.reserve(100000);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = -20; k <= 20; ++k) {
      if (angles_only) {
        pred.predict_angles(e, f.angles[i], k * 0.05, angles);
      } else {
        pred.predict(e, f.angles[i], k * 0.05, hp);
      }
      benchmark::DoNotOptimize(angles);
      benchmark::DoNotOptimize(hp);
    }
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  state.counters["p50_us"] = percentile(us, 0.50);
  state.counters["p99_us"] = percentile(us, 0.99);
  state.counters["max_us"] = percentile(us, 1.0);
}

int register_all() {
  for (bool angles_only : {false, true}) {
    const std::string name = std::string("BM_Trajectory/") + (angles_only ? "predict_angles" : "predict");
    benchmark::RegisterBenchmark(name.c_str(), BM_Trajectory, angles_only)->Unit(benchmark::kMicrosecond)->Iterations(3000);
  }
  for (MheFormulation f : {MheFormulation::Condensed, MheFormulation::Full}) {
    for (int m : {0, 5, 10, 15}) {
      for (int N : {1, 5, 10, 20}) {
        const std::string name = std::string("BM_Step/") + to_string(f) + "/m:" + std::to_string(m) + "/N:" + std::to_string(N);
        auto* b = benchmark::RegisterBenchmark(name.c_str(), BM_Step, f, m, N)->Unit(benchmark::kMicrosecond);
        // The full formulation at large windows costs tens to hundreds of ms per step:
        // bound its iterations so the whole suite stays within minutes.
        // At N = 20 a full step is 0.3-3 s (dense SLSQP on up to 378 variables, 200 evaluations),
        // so those rows time 30 steps: their p99 is then the maximum of 30.
        if (f == MheFormulation::Full) b->Iterations(N >= 20 ? 30 : N >= 10 ? 200 : 1000);
        else b->Iterations(3000);
      }
    }
  }
  return 0;
}
const int registered = register_all();

}  // namespace
}  // namespace gaitcast

BENCHMARK_MAIN();
