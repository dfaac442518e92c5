// gaitcast adapt: personalizes a generic model to one person from a few strides (MAP with the
// generic model as the prior, docs/method.md G40). Reads the training format, which is also what
// `gaitcast record` writes (with --events); needs no DDS.
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "commands.hpp"
#include "data/sha256.hpp"
#include "data/trial_io.hpp"
#include "learning/adaptation.hpp"
#include "model/model_io.hpp"
#include "validation/subject_timing.hpp"

namespace gaitcast::cli {

namespace {

struct AdaptOptions {
  std::string model;
  std::vector<std::string> data;
  std::string out;
  double first_s = 0.0;
  AdaptationConfig cfg;
  bool no_recenter = false;
};

/// A trial file of another joint layout is an error, not a skipped file (G41): adapting on
/// fewer trials than the user gave, silently, would be worse than stopping.
bool is_layout_error(const std::string& reason) {
  for (const char* key : {"wrong header", "missing header", "wrong number of columns", "missing required column",
                          "missing column labels"})
    if (reason.find(key) != std::string::npos) return true;
  return false;
}

int fail(const std::string& what) {
  std::fprintf(stderr, "gaitcast adapt: %s\n", what.c_str());
  return 2;
}

int run_adapt(AdaptOptions o) {
  o.cfg.recenter_latent = !o.no_recenter;
  GaitModel generic;
  std::string sha;
  try {
    generic = load_model(o.model);
    sha = sha256_file(o.model);
  } catch (const std::exception& e) {
    return fail(std::string("cannot use the generic model: ") + e.what());
  }
  Dataset data;
  try {
    data = load_dataset(o.data);
  } catch (const std::exception& e) {
    const std::string what = e.what();
    if (is_layout_error(what)) return fail("the data is not in the trial format (" + what + ")");
    if (what.find("events file not found") != std::string::npos) {
      return fail(what + "\n  (`gaitcast record` without --events writes none: add <trial>_events.csv, time_s on the "
                         "trial's axis, as its .recording.json says)");
    }
    return fail(what);
  }
  std::fprintf(stderr, "[adapt] %s\n", data.report.summary().c_str());
  for (const auto& e : data.report.entries) {
    if (!e.used && !e.companion && is_layout_error(e.reason)) {
      return fail(e.path + " is not in the trial format (" + e.reason +
                  "); adapt reads time_s,hip_l,knee_l,ankle_l,hip_r,knee_r,ankle_r in degrees");
    }
  }
  if (o.first_s > 0.0) {
    try {
      for (Trial& t : data.trials) t = trial_head(t, o.first_s);
    } catch (const AdaptationError& e) {
      return fail(e.what());
    }
  }
  AdaptationReport report;
  GaitModel personal;
  try {
    personal = adapt_model(generic, {o.model, sha}, data, o.cfg, &report);
  } catch (const AdaptationError& e) {
    return fail(e.what());
  }
  try {
    // G42: where this person's recorded events fall in the adapted model's phase (Table II defaults).
    const SubjectTiming timing = validation::learn_subject_timing(personal, data, validation::TrialRunConfig{});
    personal = personal.with_subject_timing(timing);
    for (Leg leg : {Leg::Left, Leg::Right}) {
      std::string line;
      for (GaitEvent e : kAllEvents) {
        const auto l = static_cast<std::size_t>(leg), k = static_cast<std::size_t>(e);
        char buf[64];
        std::snprintf(buf, sizeof buf, " %s %+.3f (%d)", to_string(e), timing.offset[l][k], timing.events[l][k]);
        line += buf;
      }
      std::fprintf(stderr, "[adapt] event timing %s, cycles (events):%s (G42)\n", leg == Leg::Left ? "L" : "R", line.c_str());
    }
  } catch (const std::exception& e) {
    return fail(std::string("event timing (G42): ") + e.what());
  }
  save_model(personal, o.out);
  std::printf("%s\n", report.summary().c_str());
  for (Joint j : kAllJoints) {
    const double r = report.joint_correlation[static_cast<std::size_t>(j)];
    // Passed G41 but barely like the model: the adapted mean carries this joint (wbds ankle: 0.06).
    if (r < 0.3) {
      std::fprintf(stderr, "[adapt] note: this person's mean %s velocity correlates only %.2f with the generic model's\n",
                   to_string(j), r);
    }
  }
  if (report.strides() < 10) {
    std::fprintf(stderr, "[adapt] warning: only %d strides; with n0 = %g the generic model still dominates\n",
                 report.strides(), o.cfg.prior_strides);
  }
  std::printf("adapted %s -> %s (%d strides, n0 = %g)\n", o.model.c_str(), o.out.c_str(), report.strides(),
              o.cfg.prior_strides);
  return 0;
}

}  // namespace

Command add_adapt(CLI::App& app) {
  auto* sub = app.add_subcommand("adapt", "Personalize a generic model from a few strides of one person (MAP, G40)");
  auto o = std::make_shared<AdaptOptions>();
  sub->add_option("--model", o->model, "Generic model file (JSON), the prior")->required();
  sub->add_option("--data", o->data, "Folder(s) of the person's trials (training or `gaitcast record` format)")
      ->required()->expected(1, -1);
  sub->add_option("--out", o->out, "Adapted model file to write (JSON)")->required();
  sub->add_option("--prior-strides", o->cfg.prior_strides, "n0: weight of the generic model, in strides")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  sub->add_option("--first-s", o->first_s, "Use only the first this many seconds of each trial (0 = all)")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  sub->add_option("--min-correlation", o->cfg.min_joint_correlation,
                  "G41: least correlation of each joint's mean velocity with the model's (-1 = no check)")
      ->check(CLI::Range(-1.0, 1.0))->capture_default_str();
  sub->add_flag("--no-recenter", o->no_recenter, "Move b only outside span(H) (eq. G40a without G40b)");
  sub->add_option("--min-stride", o->cfg.strides.min_stride_s, "Shortest plausible stride, s")->capture_default_str();
  sub->add_option("--max-stride", o->cfg.strides.max_stride_s, "Longest plausible stride, s")->capture_default_str();
  return [o]() { return run_adapt(*o); };
}

}  // namespace gaitcast::cli
