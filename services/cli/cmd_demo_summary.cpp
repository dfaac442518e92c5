// gaitcast demo-summary: what gaitcast-demo-logger received vs the replayed trial's truth
// (deploy/demo step 6; demo_summary.hpp has the method).
#include <cstdio>
#include <fstream>
#include <memory>

#include "commands.hpp"
#include "data/trial_io.hpp"
#include "demo_summary.hpp"

namespace gaitcast::cli {

Command add_demo_summary(CLI::App& app) {
  auto* sub = app.add_subcommand("demo-summary", "Compare what the demo logger received over DDS with the replayed trial");
  struct Opts {
    std::string log_dir, trial, events, json;
    bool loop = false;
    demo::SummaryOptions summary;
  };
  auto o = std::make_shared<Opts>();
  sub->add_option("--log-dir", o->log_dir, "gaitcast-demo-logger's --log-dir (events.csv, states.csv, replies.csv, joints.csv)")
      ->required();
  sub->add_option("--trial", o->trial, "The trial file the encoder-bridge replayed (time_s + six angles, deg)")->required();
  sub->add_option("--events", o->events, "Its events file (time_s,side,event)")->required();
  sub->add_option("--rate", o->summary.rate_hz, "bridge.rate_hz, Hz")->required()->check(CLI::PositiveNumber);
  sub->add_option("--speed", o->summary.speed, "bridge.speed")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_flag("--loop", o->loop, "The bridge looped the trial");
  sub->add_option("--event-lead", o->summary.event_lead_s, "Evaluate events this many s before they happen")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  sub->add_option("--foot-sensor", o->summary.foot_sensor, "What fed gaitcast/sensed_events (printed)");
  sub->add_option("--json", o->json, "Write the numbers here too");
  return [o]() {
    try {
      const TrialResampler trial(read_trial_csv(o->trial, o->events), o->loop);
      const demo::DemoLogs logs = demo::read_demo_logs(o->log_dir);
      const demo::DemoSummary s = demo::summarize(trial, logs, o->summary);
      demo::print_summary(s, stdout);
      std::fflush(stdout);
      if (!o->json.empty()) {
        std::ofstream f(o->json);
        f << demo::summary_to_json(s).dump(1) << "\n";
        if (!f) throw demo::DemoInputError("cannot write " + o->json);
      }
      if (const auto problem = demo::summary_problem(s)) {
        std::fprintf(stderr, "gaitcast demo-summary: %s\n", problem->c_str());
        return 1;
      }
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gaitcast demo-summary: %s\n", e.what());
      return 1;
    }
  };
}

}  // namespace gaitcast::cli
