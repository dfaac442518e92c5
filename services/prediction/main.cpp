// gaitcast-prediction: gait events for every estimate and horizon queries (paper §IV-C).
#include "svc/service_main.hpp"
#include "prediction/prediction_app.hpp"

int main(int argc, char** argv) {
  gaitcast::prediction::PredictionConfig config;
  gaitcast::svc::ServiceDefinition def;
  def.name = "gaitcast-prediction";
  def.description =
      "Subscribes to gaitcast/gait_state, publishes gaitcast/gait_events (time to the next IC/FF/HO/TO of "
      "each leg, with std) for every state, and answers gaitcast/horizon/request with joint angle, velocity, "
      "acceleration and jerk predictions, or says that the estimate is stale / not there yet.";
  def.declare = [&](gaitcast::runtime::ConfigSchema& s) { gaitcast::prediction::add_keys(s, config); };
  def.shortcuts = {
      {"--model", "prediction.model", "Gait model file (the estimator's)"},
      {"--max-age", "prediction.max_age_s", "Staleness limit, s"},
      {"--instance", "service.instance", "Instance name"},
      {"--domain", "dds.domain_id", "DDS domain id"},
      {"--log-level", "log.level", "Log level"},
  };
  def.validate = [&] { gaitcast::prediction::validate(config); };
  def.run = [&](gaitcast::svc::ServiceContext& ctx) {
    gaitcast::prediction::PredictionApp app(config, ctx);
    return app.run();
  };
  return gaitcast::svc::service_main(argc, argv, def, config.common);
}
