#include "encoder_bridge/bridge_config.hpp"

#include <cstdio>
#include <set>

#include "data/synth.hpp"
#include "data/trial_io.hpp"
#include "dds/message_bounds.hpp"
#include "encoder_bridge/replay_source.hpp"
#include "encoder_bridge/simulated_foot_sensor.hpp"
#include "encoder_bridge/synthetic_source.hpp"

namespace gaitcast::bridge {

using runtime::ConfigError;

void add_keys(runtime::ConfigSchema& s, BridgeConfig& c) {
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
  runtime::StringRule path;
  path.allow_empty = false;
  s.add_string_list("replay.files", &c.replay_files, 1000, path, "Trial files to replay (.csv shared-data format, OpenSim .mot/.sto), one subject each");
  runtime::StringRule id;
  id.max_length = dds::kMaxIdLength;
  id.allow_empty = false;
  id.id_chars = true;
  s.add_string_list("replay.subject_ids", &c.replay_subject_ids, 1000, id, "Subject ids of replay.files (empty: from the file names)");
  s.add_bool("replay.negate_knee", &c.replay_negate_knee, "OpenSim gait2354/2392 files: knee angle is negative in flexion");
  s.add_int("synthetic.subjects", &c.synthetic_subjects, 0, 1000, "subjects", "Synthetic subjects <prefix>01, <prefix>02, ...");
  runtime::StringRule prefix;
  prefix.max_length = dds::kMaxIdLength - 3;
  prefix.allow_empty = false;
  prefix.id_chars = true;
  s.add_string("synthetic.prefix", &c.synthetic_prefix, prefix, "Id prefix of the synthetic subjects (no '_')");
  s.add_uint64("synthetic.seed", &c.synthetic_seed, "Random seed of the synthetic subjects and walks");
  s.add_double("synthetic.walk_s", &c.synthetic_walk_s, 1.0, 3600.0, "s", "Length of each generated walk before it loops");
  s.add_double("synthetic.noise_deg", &c.synthetic_noise_deg, 0.0, 10.0, "deg", "Angle sensor noise (std)");
  runtime::StringRule velocity;
  velocity.choices = {"differentiate", "exact"};
  s.add_string("synthetic.velocity", &c.synthetic_velocity, velocity,
               "differentiate: angles only, like an encoder; exact: also the noise-free velocities");
  runtime::StringRule events;
  events.choices = {"none", "simulated"};
  s.add_string("events.source", &c.events_source, events,
               "Foot sensor per subject on gaitcast/sensed_events: none, or simulated from the source's recorded events");
  runtime::StringRule kinds;
  kinds.allow_empty = false;
  s.add_string("events.kinds", &c.events_kinds, kinds, "Event kinds the simulated sensor reports, e.g. IC or IC,TO");
  s.add_double("events.delay_s", &c.events_delay_s, 0.0, 1.0, "s", "Simulated sensor: report latency after the event");
  s.add_double("events.jitter_s", &c.events_jitter_s, 0.0, 1.0, "s", "Simulated sensor: std of the stamp error (truncated at 3 sigma)");
  s.add_double("events.miss", &c.events_miss, 0.0, 0.99, "", "Simulated sensor: probability that an event is not reported");
  s.add_double("events.false_rate_hz", &c.events_false_rate_hz, 0.0, 10.0, "Hz", "Simulated sensor: false reports per second and leg");
  s.add_double("events.confidence", &c.events_confidence, 1e-3, 1.0, "", "Simulated sensor: confidence of every report");
  s.add_uint64("events.seed", &c.events_seed, "Simulated sensor: random seed");
  runtime::StringRule source_id;
  source_id.max_length = dds::kMaxIdLength;
  source_id.allow_empty = false;
  source_id.id_chars = true;
  s.add_string("events.source_id", &c.events_source_id, source_id, "SensedGaitEvent.source_id of the simulated sensor");
}

EventSensorConfig event_sensor_config(const BridgeConfig& c) {
  EventSensorConfig es;
  if (c.events_source == "none") return es;
  try {
    es.events = parse_event_kinds(c.events_kinds);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("config key 'events.kinds' = \"" + c.events_kinds + "\": " + e.what());
  }
  es.delay_s = c.events_delay_s;
  es.jitter_s = c.events_jitter_s;
  es.miss = c.events_miss;
  es.false_rate_hz = c.events_false_rate_hz;
  es.seed = c.events_seed;
  try {
    validate(es);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("config keys 'events.*': ") + e.what());
  }
  return es;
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
  (void)event_sensor_config(c);  // kinds and ranges refused here, naming the key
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
  const EventSensorConfig sensor = event_sensor_config(c);
  if (sensor.enabled()) {
    for (std::size_t i = 0; i < out.size(); ++i) {
      const RecordedEvents* recorded = out[i]->source().recorded_events();
      if (!recorded || recorded->marks.empty()) {
        throw ConfigError("config key 'events.source' = \"simulated\": subject '" + out[i]->info().subject_id +
                          "' has no recorded events (replay needs the trial's _events.csv)");
      }
      out[i]->set_event_source(std::make_unique<SimulatedFootSensor>(*recorded, sensor, c.speed, c.events_confidence,
                                                                      static_cast<std::uint64_t>(i), c.events_source_id));
    }
  }
  return out;
}

}  // namespace gaitcast::bridge
