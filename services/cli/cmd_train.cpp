// gaitcast train: learns the gait model (paper §IV-A) from one or more data folders.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "event_sensor_options.hpp"
#include "data/trial_io.hpp"
#include "model/model_io.hpp"
#include "learning/training.hpp"
#include "validation/calibration.hpp"

namespace gaitcast::cli {

Command add_train(CLI::App& app) {
  auto* sub = app.add_subcommand("train", "Learn a gait model from recorded walking (Table II defaults)");
  struct Opts {
    std::vector<std::string> data;
    std::string out;
    TrainingConfig cfg;
    double event_weight = 50.0;
    int calibration_folds = validation::CalibrationConfig{}.folds;
    int jobs = 2;
    EventSensorOptions sensor;
  };
  auto o = std::make_shared<Opts>();
  sub->add_option("--data", o->data, "Data folder(s) of trials")->required()->expected(1, -1);
  sub->add_option("--out", o->out, "Model file to write (JSON)")->required();
  sub->add_option("--modes", o->cfg.modes, "Latent modes m")->check(CLI::Range(0, 64))->capture_default_str();
  sub->add_option("--points", o->cfg.points, "Discretization points d")->check(CLI::Range(8, 1000))->capture_default_str();
  sub->add_option("--harmonics", o->cfg.harmonics, "Fourier harmonics K (0 = choose from the data)")
      ->check(CLI::Range(0, 32))->capture_default_str();
  sub->add_option("--event-weight", o->event_weight, "w_FF = w_HO = w_TO")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--cutoff-hz", o->cfg.filter.cutoff_hz, "Zero-lag low-pass cutoff, Hz")->capture_default_str();
  sub->add_option("--min-stride", o->cfg.strides.min_stride_s, "Shortest plausible stride, s")->capture_default_str();
  sub->add_option("--max-stride", o->cfg.strides.max_stride_s, "Longest plausible stride, s")->capture_default_str();
  sub->add_option("--calibration-folds", o->calibration_folds,
                  "Calibrate the predicted uncertainty by subject-grouped cross-validation (docs/method.md G10; 0 = off)")
      ->check(CLI::Range(0, 100))->capture_default_str();
  sub->add_option("--jobs", o->jobs, "Worker threads for the calibration")->check(CLI::Range(1, 64))->capture_default_str();
  add_event_sensor_options(sub, o->sensor);  // G14: calibrate for the sensed case
  return [o]() {
    const auto t0 = std::chrono::steady_clock::now();
    o->cfg.event_weight = {o->event_weight, o->event_weight, o->event_weight};
    validate(o->cfg);
    std::fprintf(stderr, "[train] loading %zu folder(s)\n", o->data.size());
    const Dataset data = load_dataset(o->data);
    std::fprintf(stderr, "[train] %s\n", data.report.summary().c_str());
    TrainingReport report;
    const GaitModel model = train_model(data, o->cfg, &report,
                                        [](const std::string& msg) { std::fprintf(stderr, "[train] %s\n", msg.c_str()); });
    validation::CalibrationConfig cc;
    cc.folds = o->calibration_folds;
    cc.jobs = o->jobs;
    validation::TrialRunConfig run;  // the estimator and predictor as deployed (Table II defaults)
    run.filter = o->cfg.filter;
    run.event_sensor = event_sensor_config(o->sensor);
    const auto cal = validation::calibrate_uncertainty(data, o->cfg, run, cc);
    const GaitModel out = cal.factors.calibrated() ? model.with_calibration(cal.factors) : model;
    if (cal.factors.calibrated()) {
      const auto& f = cal.factors;
      std::fprintf(stderr,
                   "[train] uncertainty calibrated (%d folds, %lld held-out predictions): std x angle %.2f velocity %.2f, "
                   "events IC %.2f FF %.2f HO %.2f TO %.2f from folds holding out each %s (G14), foot sensor %s (held-out "
                   "95 %% coverage before: angle %.3f velocity %.3f)\n",
                   f.folds, static_cast<long long>(f.samples), f.angle, f.velocity, f.event[0], f.event[1], f.event[2],
                   f.event[3], cal.events_grouped_by.c_str(), f.event_sensor.empty() ? "none" : f.event_sensor.c_str(), cal.angle.fraction(), cal.velocity.fraction());
      if (cal.events_applied[0].n > 0)
        std::fprintf(stderr, "[train] with the sensor, the folds re-run with these factors covered IC %.3f FF %.3f HO %.3f TO %.3f before the correction (G14b)\n",
                     cal.events_applied[0].fraction(), cal.events_applied[1].fraction(), cal.events_applied[2].fraction(),
                     cal.events_applied[3].fraction());
      for (GaitEvent e : cal.events_filled)
        std::fprintf(stderr, "[train] %s: fewer than %lld held-out errors, factor filled in from the other kinds (G14a)\n",
                     to_string(e), static_cast<long long>(cc.min_samples));
    } else {
      std::fprintf(stderr, "[train] uncertainty NOT calibrated: %s\n", cal.skipped.c_str());
    }
    save_model(out, o->out);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s\n", report.summary().c_str());
    std::printf("model: m = %d, K = %d, sigma2 = %.4g -> %s (%.2f s)\n", model.modes(), model.harmonics(),
                model.sigma2(), o->out.c_str(), secs);
    return 0;
  };
}

}  // namespace gaitcast::cli
