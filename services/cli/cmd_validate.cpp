// gaitcast validate: the paper's evaluation (§V, Tables I–III, Figs. 4–7) on recorded trials,
// leave-one-subject-out or with a fixed model. Writes OUTDIR/metrics.json, report.md, CSVs and
// (through plot_validation.py beside this binary) the PNG figures.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "event_sensor_options.hpp"
#include "data/sha256.hpp"
#include "data/trial_io.hpp"
#include "model/model_io.hpp"
#include "data/event_sensor_sim.hpp"
#include "validation/lodo.hpp"
#include "validation/report.hpp"
#include "validation/validation.hpp"

namespace gaitcast::cli {

namespace {

namespace fs = std::filesystem;
using namespace gaitcast::validation;

struct ValidateOpts {
  std::vector<std::string> data, peer_train_data;
  std::string protocol, model, out, input = "causal", formulation = "condensed", event_rule = "grace";
  std::string figure_trial;
  int jobs = 1;
  int window = EstimatorConfig{}.window;
  int modes = TrainingConfig{}.modes;
  double q_scale = 1.0, baseline_q_factor = 0.1, diff_cutoff_hz = 15.0;
  double adapt_q_factor = EstimatorConfig{}.adapt_q_factor;
  EventSensorOptions sensor;
  int calibration_folds = validation::CalibrationConfig{}.folds;
  bool no_plots = false, no_peers = false;
  double calibration_walk_s = 0.0, prior_strides = AdaptationConfig{}.prior_strides;
};

/// Runs the figure script that CMake copies next to this binary; never fails the command.
void make_figures(const std::string& out) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path script = exe.parent_path() / "plot_validation.py";
  if (ec || !fs::exists(script)) {
    std::fprintf(stderr, "[validate] figures NOT made: %s not found (it is copied into build/bin by CMake)\n",
                 script.string().c_str());
    return;
  }
  // `python3` first, as documented; then Debian's own interpreter, which python3-matplotlib
  // installs into (a pyenv or venv python3 earlier on PATH usually lacks it).
  std::string python;
  for (const char* candidate : {"python3", "/usr/bin/python3"}) {
    const std::string probe = std::string(candidate) + " -c 'import matplotlib' > /dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) {
      python = candidate;
      break;
    }
  }
  if (python.empty()) {
    std::fprintf(stderr,
                 "[validate] figures NOT made: no python3 with matplotlib (tried python3, /usr/bin/python3; Debian: "
                 "apt-get install python3-matplotlib). metrics.json, report.md and the CSVs were written; rerun\n"
                 "           python3 %s %s\n",
                 script.string().c_str(), out.c_str());
    return;
  }
  if (python != "python3") std::fprintf(stderr, "[validate] python3 on PATH lacks matplotlib; using %s\n", python.c_str());
  const std::string cmd = python + " '" + script.string() + "' '" + out + "'";
  if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "[validate] figure script failed: %s\n", cmd.c_str());
}

void print_summary(const nlohmann::json& m) {
  auto f = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
  std::printf("protocol %s: %d subjects, %d trials, %d strides, %lld instants\n", m["protocol"].get<std::string>().c_str(),
              m["subjects"].get<int>(), m["trials"].get<int>(), m["strides"].get<int>(),
              static_cast<long long>(m["instants"].get<std::int64_t>()));
  std::printf("knee velocity error std A/B/C: %.1f / %.1f / %.1f %% of range\n",
              f(m["trajectory"]["knee"]["velocity"]["0.1"]["std_pct"]), f(m["trajectory"]["knee"]["velocity"]["0.5"]["std_pct"]),
              f(m["trajectory"]["knee"]["velocity"]["1.0"]["std_pct"]));
  for (auto it = m["events"].begin(); it != m["events"].end(); ++it) {
    const auto& e = it.value();
    std::printf("event %s (%s): median %.1f ms, IQR %.1f ms, n %d\n", it.key().c_str(),
                m["default_event_rule"].get<std::string>().c_str(), f(e["median_ms"]), f(e["iqr_ms"]), e["n"].get<int>());
  }
  std::printf("phase RMSE %.2f %%; coverage angle %.3f velocity %.3f events %.3f; step p50 %.0f us p99 %.0f us\n",
              f(m["phase_rmse_pct"]), f(m["interval_coverage_95"]["angle"]), f(m["interval_coverage_95"]["velocity"]),
              f(m["interval_coverage_95"]["events"]), f(m["step_time_us"]["p50"]), f(m["step_time_us"]["p99"]));
  const nlohmann::json& p = m["peers"];
  if (p.contains("not_run")) std::printf("peers: not run (%s)\n", p["not_run"].get<std::string>().c_str());
  for (const char* name : {"timer", "adaptive_oscillator"}) {
    if (!p.contains(name)) continue;
    const nlohmann::json& q = p[name];
    const nlohmann::json ic = q["events"].contains("IC") ? q["events"]["IC"] : nlohmann::json::object();
    std::printf("peer %s: phase RMSE %.2f %%, IC median %.1f ms IQR %.1f ms n %d, %lld instants without prediction\n",
                name, f(q["phase_rmse_pct"]), f(ic.value("median_ms", nlohmann::json())), f(ic.value("iqr_ms", nlohmann::json())),
                ic.value("n", 0), static_cast<long long>(q["instants_without_prediction"].get<std::int64_t>()));
  }
}

int run_lodo_command(const ValidateOpts& o, const ValidationConfig& cfg, std::chrono::steady_clock::time_point t0) {
  std::vector<NamedDataset> sets;
  for (const std::string& dir : o.data) {
    NamedDataset s;
    s.name = fs::path(dir).lexically_normal().filename().string();
    if (s.name.empty()) s.name = fs::path(dir).lexically_normal().parent_path().filename().string();
    s.data = load_dataset({dir});
    std::fprintf(stderr, "[validate] %s: %s\n", s.name.c_str(), s.data.report.summary().c_str());
    sets.push_back(std::move(s));
  }
  const std::vector<LodoFold> folds = run_lodo(sets, cfg);
  write_lodo_outputs(folds, o.out);
  for (const LodoFold& f : folds) {
    const std::string sub = (fs::path(o.out) / f.held_out).string();
    if (!o.no_plots) make_figures(sub);
    std::printf("== held out %s ==\n", f.held_out.c_str());
    print_summary(metrics_json(f.result));
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("wrote %s/metrics.json, report.md and one folder per data set (%.1f s)\n", o.out.c_str(), secs);
  return 0;
}

}  // namespace

Command add_validate(CLI::App& app) {
  auto* sub = app.add_subcommand("validate", "Reproduce the paper's evaluation (LOSO, fixed model, or personalized) on recorded trials");
  auto o = std::make_shared<ValidateOpts>();
  sub->add_option("--data", o->data, "Data folder(s) of trials")->required()->expected(1, -1);
  sub->add_option("--out", o->out, "Output folder (metrics.json, report.md, CSVs, PNGs)")->required();
  sub->add_option("--protocol", o->protocol,
                  "loso, fixed-model, lodo (leave one data folder out) or personalize (default: fixed-model with "
                  "--model, else loso)")
      ->check(CLI::IsMember({"loso", "fixed-model", "lodo", "personalize"}));
  sub->add_option("--model", o->model, "Model file for the fixed-model and personalize protocols (the generic one)");
  sub->add_option("--jobs", o->jobs, "Worker threads (trials run in parallel)")->check(CLI::Range(1, 64))->capture_default_str();
  sub->add_option("--input", o->input, "Estimator input: causal (online differentiator) or zero-lag (filtfilt)")
      ->check(CLI::IsMember({"causal", "zero-lag"}))->capture_default_str();
  sub->add_option("--diff-cutoff-hz", o->diff_cutoff_hz, "Causal differentiator cutoff, Hz")->capture_default_str();
  sub->add_option("--window", o->window, "MHE window N (Table II: 10)")->check(CLI::Range(1, 200))->capture_default_str();
  sub->add_option("--q-scale", o->q_scale, "Multiply the process noise q_v, q_s, q_x")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--adapt-q-factor", o->adapt_q_factor,
                  "Experiment: the estimator's NIS-driven process-noise boost on v, s (1 disables)")
      ->check(CLI::Range(1.0, 1e6))->capture_default_str();
  sub->add_option("--formulation", o->formulation, "MHE formulation")->check(CLI::IsMember({"condensed", "full"}))->capture_default_str();
  sub->add_option("--event-rule", o->event_rule, "Rule reported under \"events\" (all rules are reported)")
      ->check(CLI::IsMember({"grace", "next-cycle"}))->capture_default_str();
  sub->add_option("--modes", o->modes, "LOSO: latent modes m of each fold's model")->check(CLI::Range(1, 64))->capture_default_str();
  sub->add_option("--baseline-q-factor", o->baseline_q_factor, "Process-noise factor of the mean-only run (paper: 0.1)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--figure-trial", o->figure_trial, "Trial shown in Figs. 4-5 (default: the longest)");
  sub->add_flag("--no-plots", o->no_plots, "Do not run the figure script");
  sub->add_option("--calibration-folds", o->calibration_folds,
                  "loso/lodo: calibrate each fold's uncertainty by cross-validation over its training subjects (0 = off)")
      ->check(CLI::Range(0, 100))->capture_default_str();
  sub->add_flag("--no-peers", o->no_peers, "Do not run the peer baselines (timer, adaptive oscillators)");
  sub->add_option("--peer-train-data", o->peer_train_data,
                  "fixed-model: folder(s) of trials to fit the peers on (normally the model's training data)")
      ->expected(1, -1);
  add_event_sensor_options(sub, o->sensor);
  sub->add_option("--calibration-s", o->calibration_walk_s,
                  "personalize: adapt from each trial's first seconds, score the rest (fixed-model: score the rest only)")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  sub->add_option("--prior-strides", o->prior_strides, "personalize: n0 of docs/method.md G40")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  return [o]() {
    const auto t0 = std::chrono::steady_clock::now();
    const Protocol protocol = o->protocol.empty() ? (o->model.empty() ? Protocol::Loso : Protocol::FixedModel)
                                                  : parse_protocol(o->protocol);
    const bool needs_model = protocol == Protocol::FixedModel || protocol == Protocol::Personalize;
    if (needs_model && o->model.empty())
      throw std::invalid_argument(std::string("validate: --protocol ") + to_string(protocol) + " needs --model MODEL.json");
    if (protocol != Protocol::FixedModel && !o->peer_train_data.empty())
      throw std::invalid_argument("validate: --peer-train-data is only for --protocol fixed-model (loso and lodo fit the peers on their training sets)");
    if (!needs_model && !o->model.empty())
      throw std::invalid_argument("validate: --model is only for --protocol fixed-model and personalize (loso and lodo train their own)");
    if (protocol == Protocol::Lodo && o->data.size() < 2)
      throw std::invalid_argument("validate: --protocol lodo needs at least two --data folders (one data set each)");
    if (protocol == Protocol::Personalize && !(o->calibration_walk_s > 0.0))
      throw std::invalid_argument("validate: --protocol personalize needs --calibration-s SECONDS > 0");
    if (!needs_model && o->calibration_walk_s > 0.0)
      throw std::invalid_argument("validate: --calibration-s is for the fixed-model and personalize protocols");

    ValidationConfig cfg;
    cfg.jobs = o->jobs;
    cfg.baseline_q_factor = o->baseline_q_factor;
    cfg.figure_trial = o->figure_trial;
    cfg.peers.enabled = !o->no_peers;
    cfg.training.modes = o->modes;
    cfg.run.input = parse_input_mode(o->input);
    cfg.run.diff_cutoff_hz = o->diff_cutoff_hz;
    cfg.run.filter = cfg.training.filter;  // "measured" = the training filter
    cfg.run.estimator.window = o->window;
    cfg.run.estimator.formulation = parse_formulation(o->formulation);
    cfg.run.estimator.q_v *= o->q_scale;
    cfg.run.estimator.q_s *= o->q_scale;
    cfg.run.estimator.q_x *= o->q_scale;
    cfg.run.estimator.adapt_q_factor = o->adapt_q_factor;
    cfg.run.predictor.rule = parse_event_rule(o->event_rule);
    cfg.calibration.folds = o->calibration_folds;
    cfg.run.event_sensor = event_sensor_config(o->sensor);
    if (cfg.run.event_sensor.enabled()) {
      const EventSensorConfig& es = cfg.run.event_sensor;
      std::fprintf(stderr, "[validate] simulated foot sensor: %s, delay %.1f ms, jitter %.1f ms, miss %.2f, false %.2f Hz\n",
                   to_string(es.events).c_str(), o->sensor.delay_ms, o->sensor.jitter_ms, es.miss, es.false_rate_hz);
    }
    cfg.progress = [](const std::string& msg) { std::fprintf(stderr, "[validate] %s\n", msg.c_str()); };
    cfg.calibration_walk_s = o->calibration_walk_s;
    cfg.adaptation.prior_strides = o->prior_strides;
    const EstimatorConfig& e = cfg.run.estimator;
    std::fprintf(stderr,
                 "[validate] protocol %s, input %s (diff cutoff %.1f Hz), MHE %s N=%d, q_v %.3g q_s %.3g q_x %.3g, "
                 "adapt x%.3g, baseline q x%.3g, event rule %s, jobs %d\n",
                 to_string(protocol), o->input.c_str(), cfg.run.diff_cutoff_hz, to_string(e.formulation), e.window, e.q_v,
                 e.q_s, e.q_x, e.adapt_q_factor, cfg.baseline_q_factor, o->event_rule.c_str(), cfg.jobs);

    std::fprintf(stderr, "[validate] peer baselines: %s\n", cfg.peers.enabled ? "timer, adaptive_oscillator" : "off (--no-peers)");
    if (protocol == Protocol::Lodo) return run_lodo_command(*o, cfg, t0);
    const Dataset data = load_dataset(o->data);
    std::fprintf(stderr, "[validate] %s\n", data.report.summary().c_str());
    if (!o->peer_train_data.empty() && cfg.peers.enabled) {
      cfg.peers.fixed_model_training = std::make_shared<const Dataset>(load_dataset(o->peer_train_data));
      std::fprintf(stderr, "[validate] peer training data: %s\n", cfg.peers.fixed_model_training->report.summary().c_str());
    }
    ValidationResult res;
    if (protocol == Protocol::Loso) {
      res = run_loso(data, cfg);
    } else {
      auto model = std::make_shared<const GaitModel>(load_model(o->model));
      std::fprintf(stderr, "[validate] model %s: m = %d, K = %d\n", o->model.c_str(), model->modes(), model->harmonics());
      res = protocol == Protocol::Personalize ? run_personalized(data, *model, {o->model, sha256_file(o->model)}, cfg)
                                              : run_fixed_model(data, model, cfg);
      res.model_path = o->model;
    }
    write_outputs(res, o->out);
    const nlohmann::json m = metrics_json(res);
    if (!o->no_plots) make_figures(o->out);
    print_summary(m);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("wrote %s/metrics.json, report.md, CSVs%s (%.1f s)\n", o->out.c_str(), o->no_plots ? "" : ", figures", secs);
    return 0;
  };
}

}  // namespace gaitcast::cli
