// gaitcast train: learns the gait model (paper §IV-A) from one or more data folders.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "data/trial_io.hpp"
#include "gait/model_io.hpp"
#include "gait/training.hpp"

namespace gaitcast::cli {

Command add_train(CLI::App& app) {
  auto* sub = app.add_subcommand("train", "Learn a gait model from recorded walking (Table II defaults)");
  struct Opts {
    std::vector<std::string> data;
    std::string out;
    TrainingConfig cfg;
    double event_weight = 50.0;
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
    save_model(model, o->out);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s\n", report.summary().c_str());
    std::printf("model: m = %d, K = %d, sigma2 = %.4g -> %s (%.2f s)\n", model.modes(), model.harmonics(),
                model.sigma2(), o->out.c_str(), secs);
    return 0;
  };
}

}  // namespace gaitcast::cli
