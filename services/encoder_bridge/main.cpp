// gaitcast-encoder-bridge: publishes joint angles and velocities (JointState) of one or more
// subjects from trial replays, synthetic subjects or (see docs/encoder-driver.md) encoders.
#include "svc/service_main.hpp"
#include "encoder_bridge/bridge_app.hpp"

int main(int argc, char** argv) {
  gaitcast::bridge::BridgeConfig config;
  gaitcast::svc::ServiceDefinition def;
  def.name = "gaitcast-encoder-bridge";
  def.description =
      "Publishes gaitcast/joint_state (angles + velocities of six joints) for each subject at a fixed "
      "rate: trial files replayed at real time or xk, synthetic subjects, looping. Positions-only sources "
      "are differentiated causally; samples are stamped at the instant the filtered velocity describes.";
  def.declare = [&](gaitcast::runtime::ConfigSchema& s) { gaitcast::bridge::add_keys(s, config); };
  def.shortcuts = {
      {"--rate", "bridge.rate_hz", "Publish rate, Hz"},
      {"--speed", "bridge.speed", "Replay speed factor"},
      {"--duration", "bridge.duration_s", "Stop after this many seconds"},
      {"--replay", "replay.files", "Trial files to replay", true},
      {"--synthetic", "synthetic.subjects", "Number of synthetic subjects"},
      {"--domain", "dds.domain_id", "DDS domain id"},
      {"--log-level", "log.level", "Log level"},
  };
  def.validate = [&] { gaitcast::bridge::validate(config); };
  def.run = [&](gaitcast::svc::ServiceContext& ctx) {
    gaitcast::bridge::BridgeApp app(config, ctx);
    return app.run();
  };
  return gaitcast::svc::service_main(argc, argv, def, config.common);
}
