// gaitcast synth: writes synthetic virtual subjects in the shared-data trial format.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "data/synth.hpp"

namespace gaitcast::cli {

Command add_synth(CLI::App& app) {
  auto* sub = app.add_subcommand("synth", "Generate synthetic walking subjects (trial CSV + events + truth)");
  struct Opts {
    int subjects = 10;
    double duration = 120.0;
    double rate = 100.0;
    std::uint64_t seed = 1;
    std::string out;
    double noise_deg = 0.2;
    std::vector<double> speeds{1.0};
  };
  auto o = std::make_shared<Opts>();
  sub->add_option("--subjects", o->subjects, "Number of subjects")->check(CLI::Range(1, 999))->capture_default_str();
  sub->add_option("--duration", o->duration, "Walk duration per subject, s")->check(CLI::Range(1.0, 36000.0))->capture_default_str();
  sub->add_option("--rate", o->rate, "Sampling rate, Hz")->check(CLI::Range(10.0, 10000.0))->capture_default_str();
  sub->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  sub->add_option("--noise-deg", o->noise_deg, "Angle sensor noise std, degrees")->check(CLI::Range(0.0, 10.0))->capture_default_str();
  sub->add_option("--speeds", o->speeds,
                  "Walking speed / preferred speed of each trial of every subject (one trial per value; "
                  "a model trained on several speeds fits a change of speed within them)")
      ->check(CLI::Range(0.4, 2.0))
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--out", o->out, "Output folder")->required();
  return [o]() {
    for (int i = 1; i <= o->subjects; ++i) {
      char id[16];
      std::snprintf(id, sizeof id, "synth%02d", i);
      const SynthSubject subject = random_subject(id, o->seed);
      for (const double speed : o->speeds) {
        SynthConfig cfg;
        cfg.duration_s = o->duration;
        cfg.rate_hz = o->rate;
        cfg.seed = o->seed;
        cfg.noise_deg = o->noise_deg;
        cfg.speed_ratio = speed;
        if (o->speeds.size() > 1) {  // one trial per speed: <id>_walk_x1.25
          char suffix[32];
          std::snprintf(suffix, sizeof suffix, "walk_x%g", speed);
          cfg.trial_suffix = suffix;
        }
        const SynthTrial st = synthesize_walk(subject, cfg);
        write_synth_trial(st, o->out);
        std::fprintf(stderr, "[synth] %d/%d %s x%g: %.0f s, %zu events, stride %.2f s\n", i, o->subjects, id, speed,
                     o->duration, st.trial.events.size(), subject.preferred_stride_s);
      }
    }
    std::printf("wrote %d synthetic subjects to %s\n", o->subjects, o->out.c_str());
    return 0;
  };
}

}  // namespace gaitcast::cli
