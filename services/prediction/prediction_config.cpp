#include "prediction/prediction_config.hpp"

namespace gaitcast::prediction {

void add_keys(runtime::ConfigSchema& s, PredictionConfig& c) {
  s.add_string("prediction.model", &c.model, runtime::StringRule{}, "Gait model file, the same as the estimator's; required");
  s.add_double("prediction.max_age_s", &c.max_age_s, 0.01, 60.0, "s",
               "Estimates older than this are stale: replies say so and carry no predictions");
  s.add_double("prediction.max_horizon_s", &c.max_horizon_s, 0.0, 10.0, "s", "Longest horizon answered (longer: bad request)");
  s.add_int("prediction.max_subjects", &c.max_subjects, 1, 4096, "subjects", "Subjects kept at once");
  s.add_double("prediction.subject_timeout_s", &c.subject_timeout_s, 1.0, 86400.0, "s", "Forget a subject after this long without estimates");
  runtime::StringRule rule;
  rule.choices = {"grace", "next-cycle"};
  s.add_string("prediction.event_rule", &c.event_rule, rule, "Time-to-event rule: eq. (36) (next-cycle) or with a grace period");
  s.add_double("prediction.event_grace", &c.event_grace, 0.0, 0.49, "cycles", "Grace period of the grace rule");
  s.add_int("prediction.request_workers", &c.request_workers, 1, 16, "threads", "Threads answering horizon requests");
  s.add_int("prediction.ownership_strength", &c.common.ownership_strength, 0, 2147483647, "",
            "With dds.ownership = exclusive: this instance's strength; the primary the higher, its standby lower (G32)");
  s.add_double("prediction.monitor_hz", &c.monitor_hz, 0.0, 100.0, "Hz",
               "Rate of each subject's decimated copy on gaitcast/monitor/gait_events, for viewers such as the "
               "dashboard (G55); 0 = off");
  s.add_int("prediction.queue_depth", &c.queue_depth, 16, 65536, "samples", "Queued states or requests before the oldest is dropped");
}

void validate(const PredictionConfig& c) {
  if (c.model.empty()) throw runtime::ConfigError("config key 'prediction.model' is required (the estimator's model file)");
}

PredictorConfig predictor_config(const PredictionConfig& c) {
  PredictorConfig p;
  p.rule = parse_event_rule(c.event_rule);
  p.grace = c.event_grace;
  return p;
}

}  // namespace gaitcast::prediction
