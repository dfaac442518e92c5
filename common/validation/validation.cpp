#include "validation/validation.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "validation/subject_timing.hpp"

namespace gaitcast::validation {

namespace {

/// One unit of parallel work: a trial with the models it is evaluated with.
struct Job {
  std::size_t trial = 0;
  int fold = -1;
  std::shared_ptr<const GaitModel> latent, baseline;
  std::shared_ptr<const PeerSettings> peers;  ///< null: no peers for this trial
};

struct JobResult {
  std::optional<TrialRun> latent, baseline;
  std::map<std::string, ModelRun> peers;
  int strides = 0;
  std::string failure;
};

void check(const ValidationConfig& cfg) {
  if (cfg.jobs < 1 || cfg.jobs > 64)
    throw std::invalid_argument("validate: jobs = " + std::to_string(cfg.jobs) + " is invalid (allowed: 1..64)");
  if (!(cfg.baseline_q_factor > 0.0))
    throw std::invalid_argument("validate: baseline_q_factor = " + std::to_string(cfg.baseline_q_factor) +
                                " is invalid (allowed: > 0)");
  if (!(cfg.run.snapshot_every_s > 0.0) || cfg.run.snapshot_points < 2)
    throw std::invalid_argument("validate: snapshot_every_s must be > 0 and snapshot_points >= 2");
  validate(cfg.run.estimator);
  validate(cfg.training);
  if (!(cfg.calibration_walk_s >= 0.0))
    throw std::invalid_argument("validate: calibration_walk_s = " + std::to_string(cfg.calibration_walk_s) + " is invalid (allowed: >= 0)");
  validate(cfg.adaptation);
}

/// The paper's mean-only comparison (Fig. 7): process noise lowered 10x "to improve robustness".
EstimatorConfig baseline_estimator(const ValidationConfig& cfg) {
  EstimatorConfig e = cfg.run.estimator;
  e.q_v *= cfg.baseline_q_factor;
  e.q_s *= cfg.baseline_q_factor;
  e.q_x *= cfg.baseline_q_factor;
  return e;
}

int pick_figure_trial(const Dataset& data, const std::vector<Job>& jobs, const std::string& name) {
  int best = -1;
  for (const Job& j : jobs) {
    const Trial& t = data.trials[j.trial];
    if (!name.empty()) {
      if (t.trial_name == name) return static_cast<int>(j.trial);
      continue;
    }
    if (best < 0 || t.duration_s() > data.trials[static_cast<std::size_t>(best)].duration_s()) best = static_cast<int>(j.trial);
  }
  if (!name.empty()) throw std::invalid_argument("validate: figure trial '" + name + "' is not among the evaluated trials");
  return best;
}

/// Runs every job on cfg.jobs threads and merges in job order.
void run_jobs(const Dataset& data, const std::vector<Job>& jobs, const ValidationConfig& cfg, ValidationResult& res) {
  res.figure_trial = pick_figure_trial(data, jobs, cfg.figure_trial);
  std::vector<JobResult> out(jobs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex progress_mutex;
  const EstimatorConfig base_est = baseline_estimator(cfg);
  auto say = [&](const std::string& msg) {
    if (!cfg.progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    cfg.progress(msg);
  };
  auto worker = [&]() {
    for (std::size_t k = next++; k < jobs.size(); k = next++) {
      const Job& job = jobs[k];
      const Trial& trial = data.trials[job.trial];
      JobResult& r = out[k];
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const TrialTruth truth(trial, cfg.run.filter);
        r.strides = truth.strides();
        TrialRunConfig lc = cfg.run;
        lc.record_instants = true;
        lc.record_snapshots = static_cast<int>(job.trial) == res.figure_trial;
        r.latent = run_trial(truth, static_cast<int>(job.trial), job.latent, lc);
        TrialRunConfig bc = cfg.run;
        bc.estimator = base_est;
        bc.record_instants = bc.record_snapshots = false;
        r.baseline = run_trial(truth, static_cast<int>(job.trial), job.baseline, bc);
        if (job.peers)
          r.peers = run_trial_peers(*job.peers, truth, static_cast<int>(job.trial), r.latent->warmup_end_s,
                                    r.latent->input_delay_s, *job.latent,
                                    peer_sensed_events(trial, cfg.run.event_sensor, static_cast<int>(job.trial)));
      } catch (const std::exception& e) {
        r.failure = e.what();
      }
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      char buf[256];
      std::snprintf(buf, sizeof buf, "trial %zu/%zu %s: %s (%.1f s)", ++done, jobs.size(), trial.trial_name.c_str(),
                    r.failure.empty() ? "done" : ("FAILED: " + r.failure).c_str(), secs);
      say(buf);
    }
  };
  const int n_threads = std::min<int>(cfg.jobs, static_cast<int>(jobs.size()));
  std::vector<std::thread> pool;
  for (int i = 1; i < n_threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  std::set<std::string> subjects;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const Trial& trial = data.trials[jobs[k].trial];
    JobResult& r = out[k];
    TrialInfo& info = res.trials[jobs[k].trial];
    info.fold = jobs[k].fold;
    if (!r.failure.empty()) {
      info.failure = r.failure;
      ++res.data_excluded["trials_failed"];
      continue;
    }
    subjects.insert(trial.subject_id);
    info.strides = r.strides;
    info.warmup_end_s = r.latent->warmup_end_s;
    info.input_delay_s = r.latent->input_delay_s;
    res.strides += r.strides;
    res.latent.merge(r.latent->run);
    res.baseline.merge(r.baseline->run);
    if (cfg.peers.enabled && res.peers.not_run.empty() && !jobs[k].peers) ++res.peers.trials_without_fit;
    merge_peer_runs(res.peers, r.peers);
    res.instants.insert(res.instants.end(), r.latent->instants.begin(), r.latent->instants.end());
    res.snapshots.insert(res.snapshots.end(), r.latent->snapshots.begin(), r.latent->snapshots.end());
  }
  res.subjects = static_cast<int>(subjects.size());
}

ValidationResult start_result(const Dataset& data, const ValidationConfig& cfg, Protocol p) {
  check(cfg);
  ValidationResult res;
  res.protocol = p;
  res.config = cfg;
  res.config.progress = nullptr;
  for (const Trial& t : data.trials) {
    TrialInfo info;
    info.subject = t.subject_id;
    info.name = t.trial_name;
    info.duration_s = t.duration_s();
    info.rate_hz = t.rate_hz;
    res.trials.push_back(info);
  }
  const auto rejected = static_cast<std::int64_t>(data.report.rejected());
  if (rejected > 0) res.data_excluded["trials_rejected_at_load"] = rejected;
  return res;
}

}  // namespace

GaitModel calibrated(const GaitModel& model, const Dataset& train, const ValidationConfig& cfg) {
  if (cfg.calibration.folds == 0) return model;
  CalibrationConfig cc = cfg.calibration;
  cc.jobs = cfg.jobs;
  const CalibrationResult cal = calibrate_uncertainty(train, cfg.training, cfg.run, cc);
  return cal.factors.calibrated() ? model.with_calibration(cal.factors) : model;
}

const char* to_string(Protocol p) {
  switch (p) {
    case Protocol::Loso: return "loso";
    case Protocol::FixedModel: return "fixed-model";
    case Protocol::Lodo: return "lodo";
    case Protocol::Personalize: return "personalize";
  }
  return "unknown";
}

Protocol parse_protocol(const std::string& text) {
  if (text == "loso") return Protocol::Loso;
  if (text == "fixed-model") return Protocol::FixedModel;
  if (text == "lodo") return Protocol::Lodo;
  if (text == "personalize") return Protocol::Personalize;
  throw std::invalid_argument("protocol = '" + text + "' is invalid (allowed: loso, fixed-model, lodo, personalize)");
}

std::vector<Fold> make_loso_folds(const Dataset& data) {
  const std::vector<std::string> ids = data.subjects();
  if (ids.size() < 2)
    throw std::runtime_error("leave-one-subject-out needs at least 2 subjects, found " + std::to_string(ids.size()));
  std::vector<Fold> folds;
  for (const std::string& id : ids) {
    Fold f;
    f.held_out = id;
    for (std::size_t i = 0; i < data.trials.size(); ++i) (data.trials[i].subject_id == id ? f.test : f.train).push_back(i);
    folds.push_back(std::move(f));
  }
  return folds;
}

Dataset subset(const Dataset& data, const std::vector<std::size_t>& indices) {
  Dataset out;
  for (std::size_t i : indices) {
    const Trial& t = data.trials.at(i);
    out.trials.push_back(t);
    DatasetReport::Entry e;
    e.path = t.path;
    e.used = true;
    out.report.entries.push_back(e);
  }
  return out;
}

ValidationResult run_loso(const Dataset& data, const ValidationConfig& cfg) {
  const auto t0 = std::chrono::steady_clock::now();  // wall time includes training the folds
  ValidationResult res = start_result(data, cfg, Protocol::Loso);
  res.latent_modes = cfg.training.modes;
  res.folds = make_loso_folds(data);
  TrainingConfig mean_cfg = cfg.training;
  mean_cfg.modes = 0;  // Fig. 7 baseline: the mean trajectories and event timings only
  std::vector<Job> jobs;
  for (std::size_t f = 0; f < res.folds.size(); ++f) {
    Fold& fold = res.folds[f];
    const Dataset train = subset(data, fold.train);
    auto latent = std::make_shared<const GaitModel>(calibrated(train_model(train, cfg.training), train, cfg));
    auto baseline = std::make_shared<const GaitModel>(train_model(train, mean_cfg));
    fold.calibration = latent->calibration();
    for (const auto& file : latent->provenance().files) fold.training_files.push_back(file.path);
    const auto peers = cfg.peers.enabled ? fit_fold_peers(train, *latent, cfg.peers, cfg.run.event_sensor, static_cast<int>(f), res.peers) : nullptr;
    if (cfg.progress) {
      cfg.progress("fold " + std::to_string(f + 1) + "/" + std::to_string(res.folds.size()) + ": held out " +
                   fold.held_out + " (" + std::to_string(fold.test.size()) + " trials), trained on " +
                   std::to_string(fold.train.size()) + " trials");
    }
    for (std::size_t t : fold.test) jobs.push_back({t, static_cast<int>(f), latent, baseline, peers});
  }
  run_jobs(data, jobs, cfg, res);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

ValidationResult run_fixed_model(const Dataset& data, std::shared_ptr<const GaitModel> model,
                                 const ValidationConfig& cfg) {
  if (!model) throw std::invalid_argument("validate: null model");
  ValidationResult res = start_result(data, cfg, Protocol::FixedModel);
  res.latent_modes = model->modes();
  res.model_calibration = model->calibration();
  ValidationConfig run_cfg = cfg;  // scored after calibration_walk_s too: like-for-like with personalize
  run_cfg.run.calibration_walk_s = cfg.calibration_walk_s;
  res.config.run.calibration_walk_s = cfg.calibration_walk_s;
  // No training data here: the baseline is the model's own mean (GaitModel::mean_only(), the
  // same mean and residual variance that training with m = 0 gives).
  auto baseline = std::make_shared<const GaitModel>(model->mean_only());
  std::shared_ptr<const PeerSettings> peers;
  if (cfg.peers.enabled && cfg.calibration_walk_s > 0.0)  // the peers' scoring has no calibration walk
    res.peers.not_run = "fixed-model with a calibration walk: the peers would be scored on other instants";
  else if (cfg.peers.enabled && cfg.peers.fixed_model_training)
    peers = fit_fold_peers(*cfg.peers.fixed_model_training, *model, cfg.peers, cfg.run.event_sensor, -1, res.peers);
  else if (cfg.peers.enabled)
    res.peers.not_run = "fixed-model without --peer-train-data: no training trials to fit the peers on (G21-G22)";
  std::vector<Job> jobs;
  for (std::size_t t = 0; t < data.trials.size(); ++t) jobs.push_back({t, -1, model, baseline, peers});
  const auto t0 = std::chrono::steady_clock::now();
  run_jobs(data, jobs, run_cfg, res);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

ValidationResult run_personalized(const Dataset& data, const GaitModel& generic, const BaseModelInfo& base,
                                  const ValidationConfig& cfg) {
  if (!(cfg.calibration_walk_s > 0.0)) throw std::invalid_argument("validate: personalize needs calibration_walk_s > 0");
  ValidationResult res = start_result(data, cfg, Protocol::Personalize);
  res.latent_modes = generic.modes();
  ValidationConfig run_cfg = cfg;
  run_cfg.run.calibration_walk_s = cfg.calibration_walk_s;
  res.config.run.calibration_walk_s = cfg.calibration_walk_s;
  if (cfg.peers.enabled) res.peers.not_run = "personalize: the peers are not adapted nor scored after the calibration walk";
  std::vector<Job> jobs;
  for (std::size_t t = 0; t < data.trials.size(); ++t) {
    Dataset walk;
    try {
      walk.trials.push_back(trial_head(data.trials[t], cfg.calibration_walk_s));
      const GaitModel personal = adapt_model(generic, base, walk, cfg.adaptation);
      // G42: and where this person's events fall in its phase, from the same walk.
      auto adapted = std::make_shared<const GaitModel>(personal.with_subject_timing(learn_subject_timing(personal, walk, cfg.run)));
      jobs.push_back({t, -1, adapted, std::make_shared<const GaitModel>(adapted->mean_only()), nullptr});
    } catch (const AdaptationError& e) {
      res.trials[t].failure = std::string("adaptation: ") + e.what();
      ++res.data_excluded["trials_adaptation_failed"];
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (!jobs.empty()) run_jobs(data, jobs, run_cfg, res);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace gaitcast::validation
