// gaitcast-estimator: the moving horizon estimator (paper §IV-B) as a DDS service.
#include "svc/service_main.hpp"
#include "estimator/estimator_app.hpp"

int main(int argc, char** argv) {
  gaitcast::estimator::EstimatorServiceConfig config;
  gaitcast::svc::ServiceDefinition def;
  def.name = "gaitcast-estimator";
  def.description =
      "Subscribes to gaitcast/joint_state, runs one moving horizon estimator per subject (created on its "
      "first sample) on a worker pool, and publishes gaitcast/gait_state every step. Bad samples are "
      "rejected and counted by reason in gaitcast/service_status; gaps are bridged by prediction.";
  def.declare = [&](gaitcast::runtime::ConfigSchema& s) { gaitcast::estimator::add_keys(s, config); };
  def.shortcuts = {
      {"--model", "estimator.model", "Gait model file"},
      {"--rate", "estimator.rate_hz", "Estimator steps per second and subject"},
      {"--workers", "estimator.workers", "Worker threads (0 = cores)"},
      {"--shard", "shard.subjects", "Serve only these subject ids", true},
      {"--instance", "service.instance", "Instance name"},
      {"--domain", "dds.domain_id", "DDS domain id"},
      {"--log-level", "log.level", "Log level"},
  };
  def.validate = [&] { gaitcast::estimator::validate(config); };
  def.run = [&](gaitcast::svc::ServiceContext& ctx) {
    gaitcast::estimator::EstimatorApp app(config, ctx);
    return app.run();
  };
  return gaitcast::svc::service_main(argc, argv, def, config.common);
}
