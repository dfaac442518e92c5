#include "validation/calibration.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "validation/trial_truth.hpp"
#include "validation/validation.hpp"

namespace gaitcast::validation {

namespace {

struct Task {
  std::size_t trial;
  std::shared_ptr<const GaitModel> model;
};

/// G14: the folder a trial was loaded from stands for its data set (lab).
std::string data_set_of(const Trial& t) { return std::filesystem::path(t.path).parent_path().lexically_normal().string(); }

/// "IC,TO, delay 10 ms, jitter 5 ms, miss 0.05, false 0 Hz"; empty without a sensor.
std::string describe(const EventSensorConfig& s) {
  if (!s.enabled()) return {};
  char buf[160];
  std::snprintf(buf, sizeof buf, ", delay %g ms, jitter %g ms, miss %g, false %g Hz", s.delay_s * 1e3, s.jitter_s * 1e3,
                s.miss, s.false_rate_hz);
  return to_string(s.events) + buf;
}

double factor(const Coverage& c, const CalibrationConfig& cfg) {
  if (c.n < cfg.min_samples) return 1.0;
  return std::clamp(c.scale_for(cfg.target), cfg.min_factor, cfg.max_factor);
}

/// Held-out errors of one way of forming folds.
struct Collected {
  Coverage angle, velocity;
  std::array<Coverage, kEvents> events{};
  int folds = 0, failed = 0;
  std::size_t tasks = 0;
};

/// Trains a model on each fold's complement (group i in fold i mod K) and runs the fold's trials
/// through the estimator as validate does, collecting every held-out error against its sigma.
Collected collect(const Dataset& data, const TrainingConfig& training, const TrialRunConfig& run,
                  const CalibrationConfig& cfg, const std::vector<std::string>& groups,
                  const std::function<std::string(const Trial&)>& group_of,
                  const UncertaintyCalibration* applied = nullptr) {
  Collected out;
  const int k_folds = std::min<int>(cfg.folds, static_cast<int>(groups.size()));
  std::map<std::string, int> fold_of;
  for (std::size_t i = 0; i < groups.size(); ++i) fold_of[groups[i]] = static_cast<int>(i) % k_folds;
  std::vector<Task> tasks;
  for (int f = 0; f < k_folds; ++f) {
    std::vector<std::size_t> train, test;
    for (std::size_t t = 0; t < data.trials.size(); ++t) (fold_of[group_of(data.trials[t])] == f ? test : train).push_back(t);
    std::shared_ptr<const GaitModel> model;
    try {
      const GaitModel raw = train_model(subset(data, train), training);
      model = std::make_shared<const GaitModel>(applied ? raw.with_calibration(*applied) : raw);
    } catch (const std::exception&) {
      ++out.failed;  // too few strides left: that fold is left out, counted
      continue;
    }
    for (std::size_t t : test) tasks.push_back({t, model});
  }
  out.folds = k_folds - out.failed;
  out.tasks = tasks.size();
  std::mutex mu;
  std::atomic<std::size_t> next{0};
  const int rule = static_cast<int>(run.predictor.rule);
  auto worker = [&]() {
    for (std::size_t k = next++; k < tasks.size(); k = next++) {
      TrialRunConfig rc = run;
      rc.record_instants = rc.record_snapshots = false;
      TrialRun tr;
      try {
        const TrialTruth truth(data.trials[tasks[k].trial], run.filter);
        tr = run_trial(truth, static_cast<int>(tasks[k].trial), tasks[k].model, rc);
      } catch (const std::exception&) {
        continue;  // a trial validate would also report as failed
      }
      std::lock_guard<std::mutex> lock(mu);
      const MetricBlock& blk = tr.run.main;
      out.angle.merge(blk.angle_coverage);
      out.velocity.merge(blk.velocity_coverage);
      for (const EventError& e : blk.events[static_cast<std::size_t>(rule)])
        out.events[static_cast<std::size_t>(e.event)].add(e.predicted_s - e.t_event_s, e.std_s);
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < std::min<int>(cfg.jobs, static_cast<int>(tasks.size())); ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return out;
}

std::string subject_of(const Trial& t) { return t.subject_id; }

/// G14: the event folds hold out whole data sets when there are several (empty, tasks 0, when
/// there are not or none could be trained; the caller then uses subject folds).
Collected collect_by_data_set(const Dataset& data, const TrainingConfig& training, const TrialRunConfig& run,
                              const CalibrationConfig& cfg, const UncertaintyCalibration* applied = nullptr) {
  std::set<std::string> names;
  for (const Trial& t : data.trials) names.insert(data_set_of(t));
  if (!cfg.by_data_set || names.size() < 2) return {};
  return collect(data, training, run, cfg, {names.begin(), names.end()}, data_set_of, applied);
}

/// G14a: a kind with too few held-out errors (a training lab without it) is not left at 1. With
/// enough subject-fold errors it gets that factor times the lab-to-subject ratio the other kinds
/// show; with none, the other kinds' factor. Both geometric means.
void fill_rare_event_factors(const std::array<Coverage, kEvents>& events, const Collected* by_subject,
                             const CalibrationConfig& cfg, UncertaintyCalibration* c, std::vector<GaitEvent>* filled) {
  double log_ratio = 0.0, log_factor = 0.0;
  int n_ratio = 0, n_factor = 0;
  std::vector<GaitEvent> rare;
  for (GaitEvent ev : kAllEvents) {
    const auto i = static_cast<std::size_t>(ev);
    if (events[i].n < cfg.min_samples) {
      rare.push_back(ev);
      continue;
    }
    log_factor += std::log(c->event[i]);
    ++n_factor;
    if (by_subject && by_subject->events[i].n >= cfg.min_samples) {
      log_ratio += std::log(c->event[i] / factor(by_subject->events[i], cfg));
      ++n_ratio;
    }
  }
  if (n_factor == 0) return;  // nothing learned for any kind: every factor stays 1
  for (GaitEvent ev : rare) {
    const auto i = static_cast<std::size_t>(ev);
    const bool subject_known = by_subject && n_ratio > 0 && by_subject->events[i].n >= cfg.min_samples;
    const double f = subject_known ? factor(by_subject->events[i], cfg) * std::exp(log_ratio / n_ratio)
                                   : std::exp(log_factor / n_factor);
    c->event[i] = std::clamp(f, cfg.min_factor, cfg.max_factor);
    filled->push_back(ev);
  }
}

}  // namespace

std::array<Coverage, kEvents> event_fold_coverage(const Dataset& data, const TrainingConfig& training,
                                                 const TrialRunConfig& run, const CalibrationConfig& cfg,
                                                 const UncertaintyCalibration& factors) {
  const Collected by_set = collect_by_data_set(data, training, run, cfg, &factors);
  if (by_set.tasks > 0) return by_set.events;
  return collect(data, training, run, cfg, data.subjects(), subject_of, &factors).events;
}

CalibrationResult calibrate_uncertainty(const Dataset& data, const TrainingConfig& training,
                                        const TrialRunConfig& run, const CalibrationConfig& cfg) {
  if (cfg.folds < 0 || cfg.folds > 100) throw std::invalid_argument("calibration: folds must be in 0..100");
  if (!(cfg.target > 0.5 && cfg.target < 1.0)) throw std::invalid_argument("calibration: target must be in (0.5, 1)");
  if (cfg.jobs < 1 || cfg.jobs > 64) throw std::invalid_argument("calibration: jobs must be in 1..64");
  CalibrationResult res;
  const std::vector<std::string> ids = data.subjects();
  if (cfg.folds == 0) {
    res.skipped = "calibration off";
    return res;
  }
  if (ids.size() < 2) {
    res.skipped = "calibration needs at least 2 subjects, found " + std::to_string(ids.size());
    return res;
  }
  // G10: subject-grouped folds, so no subject is both trained and scored.
  const Collected by_subject = collect(data, training, run, cfg, ids, subject_of);
  if (by_subject.tasks == 0) {
    res.skipped = "calibration: no fold could be trained";
    return res;
  }
  // G14: with several data sets, event times are calibrated on folds that hold out whole data
  // sets: a new lab's event definitions shift its event times, not its joint velocities.
  const Collected by_set = collect_by_data_set(data, training, run, cfg);
  const bool events_by_set = by_set.tasks > 0;
  res.events_grouped_by = events_by_set ? "data set" : "subject";
  const Collected& ev_src = events_by_set ? by_set : by_subject;
  res.angle = by_subject.angle;
  res.velocity = by_subject.velocity;
  res.events = ev_src.events;
  res.folds_failed = by_subject.failed + by_set.failed;

  UncertaintyCalibration& c = res.factors;
  c.folds = by_subject.folds;
  c.event_folds = res.events_grouped_by;
  c.event_sensor = describe(run.event_sensor);
  c.target = cfg.target;
  c.angle = factor(res.angle, cfg);
  c.velocity = factor(res.velocity, cfg);
  c.samples = res.angle.n + res.velocity.n;
  for (GaitEvent ev : kAllEvents) {
    const Coverage& e = res.events[static_cast<std::size_t>(ev)];
    c.event[static_cast<std::size_t>(ev)] = factor(e, cfg);
    c.samples += e.n;
  }
  fill_rare_event_factors(res.events, events_by_set ? &by_subject : nullptr, cfg, &c, &res.events_filled);
  if (run.event_sensor.enabled()) {
    // G14b: with a foot sensor the event sigma is fused with the sensor's own forecast (G11,
    // G13), so it does not scale with the factor: run the event folds once more with the
    // factors applied and correct each by what its intervals still miss.
    res.events_applied = event_fold_coverage(data, training, run, cfg, c);
    for (GaitEvent ev : kAllEvents) {
      const auto i = static_cast<std::size_t>(ev);
      if (res.events_applied[i].n < cfg.min_samples) continue;
      c.event[i] = std::clamp(c.event[i] * res.events_applied[i].scale_for(cfg.target), cfg.min_factor, cfg.max_factor);
    }
  }
  return res;
}

}  // namespace gaitcast::validation
