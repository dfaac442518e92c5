#include "encoder_bridge/bridge_config.hpp"

#include <cstdio>
#include <set>

#include "data/synth.hpp"
#include "data/trial_io.hpp"
#include "dds/message_bounds.hpp"
#include "encoder_bridge/replay_source.hpp"
#include "encoder_bridge/synthetic_source.hpp"

namespace gaitcast::bridge {

using svc::ConfigError;

void add_keys(svc::ConfigSchema& s, BridgeConfig& c) {
  s.add_double("bridge.rate_hz", &c.rate_hz, 100.0, 500.0, "Hz", "Publish rate of every subject's joint_state");
  s.add_double("bridge.speed", &c.speed, 0.1, 20.0, "x", "Source seconds per second (velocities scale with it)");
  s.add_bool("bridge.loop", &c.loop, "Restart each source at its end (else the subject stops)");
  s.add_double("bridge.duration_s", &c.duration_s, 0.0, 1e7, "s", "Stop after this long; 0 = until stopped or every source ended");
  s.add_int("bridge.wait_for_readers", &c.wait_for_readers, 0, 64, "readers",
            "Start publishing once this many joint_state readers are matched");
  s.add_double("bridge.wait_timeout_s", &c.wait_timeout_s, 0.0, 600.0, "s", "Give up waiting for readers after this long (start anyway)");
  s.add_double("bridge.cutoff_hz", &c.cutoff_hz, 1.0, 200.0, "Hz", "Cutoff of the causal differentiator (below rate_hz / 2)");
  s.add_int("bridge.stagger_slots", &c.stagger_slots, 1, 100, "slots",
            "Spread the subjects over this many instants per period (1 = all at once)");
  svc::StringRule path;
  path.allow_empty = false;
  s.add_string_list("replay.files", &c.replay_files, 1000, path, "Trial files to replay (.csv shared-data format, OpenSim .mot/.sto), one subject each");
  svc::StringRule id;
  id.max_length = dds::kMaxIdLength;
  id.allow_empty = false;
  id.id_chars = true;
  s.add_string_list("replay.subject_ids", &c.replay_subject_ids, 1000, id, "Subject ids of replay.files (empty: from the file names)");
  s.add_bool("replay.negate_knee", &c.replay_negate_knee, "OpenSim gait2354/2392 files: knee angle is negative in flexion");
  s.add_int("synthetic.subjects", &c.synthetic_subjects, 0, 1000, "subjects", "Synthetic subjects <prefix>01, <prefix>02, ...");
  svc::StringRule prefix;
  prefix.max_length = dds::kMaxIdLength - 3;
  prefix.allow_empty = false;
  prefix.id_chars = true;
  s.add_string("synthetic.prefix", &c.synthetic_prefix, prefix, "Id prefix of the synthetic subjects (no '_')");
  s.add_uint64("synthetic.seed", &c.synthetic_seed, "Random seed of the synthetic subjects and walks");
  s.add_double("synthetic.walk_s", &c.synthetic_walk_s, 1.0, 3600.0, "s", "Length of each generated walk before it loops");
  s.add_double("synthetic.noise_deg", &c.synthetic_noise_deg, 0.0, 10.0, "deg", "Angle sensor noise (std)");
  svc::StringRule velocity;
  velocity.choices = {"differentiate", "exact"};
  s.add_string("synthetic.velocity", &c.synthetic_velocity, velocity,
               "differentiate: angles only, like an encoder; exact: also the noise-free velocities");
}

void validate(const BridgeConfig& c) {
  if (!(c.cutoff_hz < 0.5 * c.rate_hz)) {
    throw ConfigError("config key 'bridge.cutoff_hz' = " + std::to_string(c.cutoff_hz) +
                      " must be below bridge.rate_hz / 2 = " + std::to_string(0.5 * c.rate_hz));
  }
  if (!c.replay_subject_ids.empty() && c.replay_subject_ids.size() != c.replay_files.size()) {
    throw ConfigError("config key 'replay.subject_ids' has " + std::to_string(c.replay_subject_ids.size()) +
                      " ids for " + std::to_string(c.replay_files.size()) + " replay.files");
  }
  if (c.replay_files.empty() && c.synthetic_subjects == 0) {
    throw ConfigError("config key 'synthetic.subjects' = 0 and no replay.files: nothing to publish");
  }
  if (c.synthetic_prefix.find('_') != std::string::npos) {
    throw ConfigError("config key 'synthetic.prefix' = \"" + c.synthetic_prefix + "\" must not contain '_'");
  }
  const double native = c.rate_hz / c.speed;
  if (c.synthetic_subjects > 0 && (native < 10.0 || native > 10000.0)) {
    throw ConfigError("config keys 'bridge.rate_hz' / 'bridge.speed' give a synthetic sample rate of " +
                      std::to_string(native) + " Hz (allowed 10..10000)");
  }
}

std::vector<std::string> synthetic_ids(const BridgeConfig& c) {
  std::vector<std::string> ids;
  for (int i = 1; i <= c.synthetic_subjects; ++i) {
    char number[8];
    std::snprintf(number, sizeof number, c.synthetic_subjects > 99 ? "%03d" : "%02d", i);
    ids.push_back(c.synthetic_prefix + number);
  }
  return ids;
}

std::vector<std::unique_ptr<JointPipeline>> make_pipelines(const BridgeConfig& c) {
  std::vector<std::unique_ptr<JointPipeline>> out;
  std::set<std::string> seen;
  auto check_id = [&](const std::string& id, const std::string& key) {
    if (id.empty() || id.size() > dds::kMaxIdLength) {
      throw ConfigError("config key '" + key + "': subject id '" + id + "' must be 1..32 characters");
    }
    if (!seen.insert(id).second) throw ConfigError("config key '" + key + "': subject id '" + id + "' used twice");
  };
  TrialReadOptions options;
  options.opensim_negate_knee = c.replay_negate_knee;
  options.require_full_stride = false;
  for (std::size_t i = 0; i < c.replay_files.size(); ++i) {
    Trial trial;
    try {
      trial = read_trial(c.replay_files[i], options);
    } catch (const std::exception& e) {
      throw ConfigError("config key 'replay.files': " + std::string(e.what()));
    }
    const std::string id = c.replay_subject_ids.empty() ? trial.subject_id : c.replay_subject_ids[i];
    check_id(id, c.replay_subject_ids.empty() ? "replay.files" : "replay.subject_ids");
    out.push_back(std::make_unique<JointPipeline>(
        std::make_unique<ReplaySource>(std::move(trial), id, c.rate_hz, c.speed, c.loop), c.rate_hz, c.cutoff_hz));
  }
  SynthConfig synth;
  synth.duration_s = c.synthetic_walk_s;
  synth.rate_hz = c.rate_hz / c.speed;
  synth.seed = c.synthetic_seed;
  synth.noise_deg = c.synthetic_noise_deg;
  for (const std::string& id : synthetic_ids(c)) {
    check_id(id, "synthetic.prefix");
    const SynthSubject subject = random_subject(id, c.synthetic_seed);
    out.push_back(std::make_unique<JointPipeline>(
        std::make_unique<SyntheticSource>(subject, synth, c.synthetic_velocity == "exact", c.loop), c.rate_hz,
        c.cutoff_hz));
  }
  return out;
}

}  // namespace gaitcast::bridge
