// gaitcast record: subscribes to gaitcast/joint_state for one subject and writes trials in the
// training format (write_trial_csv), so walks with the exoskeleton can join the training set.
//
// Gait events: encoders measure none, and training needs IC events (load_dataset rejects a
// trial with fewer than two ICs on a leg). Events therefore come from --events, a CSV
// (time_s,side,event) on the source's monotonic clock, e.g. a foot-switch logger on the
// exoskeleton computer. Without it no events file is written at all, only a
// <trial>.recording.json note saying so: the trial is then rejected by training with
// "events file missing" until one is added, rather than being accepted with invented events
// or rejected with a misleading "too short". The predicted gait_events are deliberately not
// offered as a source: retraining on the model's own predictions would teach it its errors.
#include <cctype>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <gaitcastPubSubTypes.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "data/trial_io.hpp"
#include "dds/message_bounds.hpp"
#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/topic_names.hpp"
#include "record_session.hpp"
#include "runtime/bounded_queue.hpp"
#include "runtime/stop_signal.hpp"

namespace gaitcast::cli {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct RecordOptions {
  std::string subject;
  std::string out;
  std::string file_subject;
  std::string events_file;
  double duration_s = 0.0;
  record::RecordSettings settings;
  std::uint32_t domain = 0;
  std::string profiles_file;
  std::string profile;
  std::size_t queue = 8192;
};

std::string utc_stamp(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}

bool id_chars(const std::string& s) {
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  }
  return true;
}

/// Events of [first, last] (trial time) from the --events file (source monotonic seconds).
std::vector<EventMark> events_for(const RecordOptions& o, double t0_s, const Trial& trial) {
  // Re-read per trial: a logger may still be appending to it while we record.
  const auto all = read_events_csv(o.events_file, 0.0, 1e12);
  std::vector<EventMark> out;
  const double first = trial.time_s(0);
  const double last = trial.time_s(trial.samples() - 1);
  for (EventMark e : all) {
    e.time_s -= t0_s;
    if (e.time_s >= first && e.time_s <= last) out.push_back(e);
  }
  return out;
}

void write_note(const fs::path& path, const nlohmann::json& note) {
  const fs::path tmp = fs::path(path).concat(".tmp");
  {
    std::ofstream f(tmp);
    f << note.dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

int run_record(const RecordOptions& o) {
  if (o.subject.empty() || o.subject.size() > dds::kMaxIdLength || !id_chars(o.subject)) {
    std::fprintf(stderr, "gaitcast record: --subject '%s' must be 1-%zu characters [A-Za-z0-9_.-]\n",
                 o.subject.c_str(), dds::kMaxIdLength);
    return 2;
  }
  RecordOptions opt = o;
  if (opt.file_subject.empty()) {
    if (opt.subject.find('_') != std::string::npos) {
      std::fprintf(stderr,
                   "gaitcast record: subject '%s' contains '_', which the trial format uses to "
                   "separate subject and trial in file names; give --file-subject\n",
                   opt.subject.c_str());
      return 2;
    }
    opt.file_subject = opt.subject;
  }
  opt.settings.file_subject = opt.file_subject;
  opt.settings.session = "rec" + utc_stamp("%Y%m%dT%H%M%S");
  try {
    record::validate(opt.settings);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "gaitcast %s\n", e.what());
    return 2;
  }
  if (!opt.events_file.empty() && !fs::is_regular_file(opt.events_file)) {
    std::fprintf(stderr, "gaitcast record: --events '%s' is not a file\n", opt.events_file.c_str());
    return 2;
  }
  fs::create_directories(opt.out);

  // The queue outlives the StopSignal: its destructor joins the watcher thread, which runs the
  // on_stop callback (queue.close()); the other order let a SIGTERM's close() notify a queue
  // being destroyed (found by ThreadSanitizer in deploy_record).
  runtime::BoundedQueue<record::JointSample> queue(opt.queue);
  runtime::StopSignal stop;
  stop.on_stop([&] { queue.close(); });

  dds::ParticipantConfig pc;
  pc.domain_id = opt.domain;
  pc.profiles_file = opt.profiles_file;
  pc.profile = opt.profile;
  pc.name = "gaitcast-record";
  pc.loopback_transports = dds::LoopbackTransports::kUdp;
  auto participant = dds::Participant::create(pc);
  dds::Topic<msg::JointStatePubSubType> topic(participant, dds::kJointStateTopic);
  // Filtered on the writer side where possible: other subjects' samples never reach us.
  auto filtered = topic.filtered(std::string(dds::kJointStateTopic) + "/record/" + opt.subject,
                                 "subject_id = %0", {"'" + opt.subject + "'"});
  dds::Reader<msg::JointStatePubSubType> reader(
      filtered, dds::StreamKind::kSensor, [&](msg::JointState&& s, const dds::fdds::SampleInfo&) {
        record::JointSample j;
        j.seq = s.seq();
        j.stamp_ns = s.stamp_ns();
        for (std::size_t c = 0; c < kChannels; ++c) {
          j.angle_rad[c] = s.angle_rad()[c];
          j.angle_valid[c] = s.angle_valid()[c];
        }
        queue.push(j);  // never blocks; the oldest is dropped (and counted) when full
      });

  std::uint64_t events_written = 0;
  record::RecordSession session(opt.settings, [&](Trial&& trial, std::int64_t first_stamp_ns,
                                                 std::int64_t t0_stamp_ns) {
    const double t0_s = static_cast<double>(t0_stamp_ns) * 1e-9;
    if (!opt.events_file.empty()) trial.events = events_for(opt, t0_s, trial);
    write_trial_csv(trial, opt.out);
    const fs::path base = fs::path(opt.out) / trial.trial_name;
    nlohmann::json note = {
        {"subject_id", opt.subject},
        {"file_subject", opt.file_subject},
        {"t0_stamp_ns", t0_stamp_ns},
        {"first_stamp_ns", first_stamp_ns},
        {"time_axis", "time_s = (JointState.stamp_ns - t0_stamp_ns) / 1e9"},
        {"rate_hz", trial.rate_hz},
        {"rows", trial.samples()},
        {"events", trial.events.size()},
        {"events_source", opt.events_file.empty() ? std::string("none") : opt.events_file},
    };
    if (opt.events_file.empty()) {
      // write_trial_csv always writes an events file; an empty one would be rejected by
      // training as "too short for one stride", which hides the real reason.
      fs::remove(fs::path(base).concat("_events.csv"));
      note["note"] = "No gait events: encoders measure none. Add " + trial.trial_name +
                     "_events.csv (time_s,side,event; time_s on this file's axis) from a foot "
                     "switch or an offline event detection before training; until then training "
                     "rejects this trial.";
    }
    events_written += trial.events.size();
    write_note(fs::path(base).concat(".recording.json"), note);
    std::fprintf(stderr, "[record] wrote %s.csv: %lld rows at %.1f Hz, t %.2f..%.2f s, %zu events\n",
                 base.c_str(), static_cast<long long>(trial.samples()), trial.rate_hz,
                 trial.time_s(0), trial.time_s(trial.samples() - 1), trial.events.size());
  });

  std::fprintf(stderr,
               "[record] subject %s from %s (domain %u, %s) into %s; %s\n", opt.subject.c_str(),
               dds::kJointStateTopic, opt.domain,
               opt.profile.empty() ? "loopback QoS" : ("profile " + opt.profile).c_str(),
               opt.out.c_str(),
               opt.duration_s > 0 ? ("for " + std::to_string(opt.duration_s) + " s").c_str()
                                  : "Ctrl-C to stop");
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long long>(opt.duration_s * 1e3));
  int rc = 0;
  try {
    while (!stop.stop_requested()) {
      if (opt.duration_s > 0 && std::chrono::steady_clock::now() >= deadline) break;
      if (auto s = queue.pop_for(100ms)) session.add(*s);
    }
    while (auto s = queue.try_pop()) session.add(*s);  // what arrived before the stop
    session.finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaitcast record: error: %s\n", e.what());
    rc = 1;
  }

  const auto& c = session.counters();
  const auto dds_counters = reader.counters();
  std::printf(
      "record: subject=%s trials=%llu rows_written=%llu received=%llu accepted=%llu "
      "dropped_not_increasing=%llu dropped_invalid=%llu dropped_queue=%llu seq_missing=%llu "
      "dds_lost=%llu interpolated=%llu splits=%llu short_discarded=%llu events=%llu\n",
      opt.subject.c_str(), (unsigned long long)c.trials, (unsigned long long)c.rows,
      (unsigned long long)c.received, (unsigned long long)c.accepted,
      (unsigned long long)c.not_increasing, (unsigned long long)c.invalid,
      (unsigned long long)queue.dropped(), (unsigned long long)c.seq_missing,
      (unsigned long long)dds_counters.lost, (unsigned long long)c.interpolated,
      (unsigned long long)c.splits, (unsigned long long)c.short_discarded,
      (unsigned long long)events_written);
  if (rc == 0 && c.trials == 0) {
    std::fprintf(stderr, "gaitcast record: nothing recorded (%s)\n",
                 c.received == 0 ? "no sample of this subject arrived: is the encoder-bridge running "
                                   "on this domain and profile?"
                                 : "no stretch of at least the minimum trial length without gaps");
    rc = 1;
  }
  if (rc == 0 && opt.events_file.empty()) {
    std::fprintf(stderr,
                 "[record] no --events: the trials have no events file yet; training needs IC "
                 "events (see the .recording.json notes and docs/deployment.md)\n");
  }
  return rc;
}

}  // namespace

Command add_record(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "record", "Record gaitcast/joint_state of one subject as training trials (CSV, degrees)");
  auto o = std::make_shared<RecordOptions>();
  sub->add_option("--subject", o->subject, "Subject id (JointState.subject_id)")->required();
  sub->add_option("--out", o->out, "Output folder")->required();
  sub->add_option("--duration", o->duration_s, "Stop after this many seconds (0 = at Ctrl-C)")
      ->check(CLI::Range(0.0, 86400.0))->capture_default_str();
  sub->add_option("--events", o->events_file,
                  "Gait events CSV (time_s,side,event), time_s on the source's monotonic clock "
                  "(JointState.stamp_ns / 1e9), e.g. from a foot switch");
  sub->add_option("--file-subject", o->file_subject,
                  "Subject part of the file names (default: --subject; must not contain '_')");
  sub->add_option("--rate", o->settings.rate_hz, "Output rate, Hz (0 = median rate of the stamps)")
      ->capture_default_str();
  sub->add_option("--max-gap", o->settings.max_gap_s, "Longer gaps split the trial, s")
      ->capture_default_str();
  sub->add_option("--max-trial", o->settings.max_trial_s, "Cut trials at this length, s")
      ->capture_default_str();
  sub->add_option("--min-trial", o->settings.min_trial_s, "Discard shorter trials, s")
      ->capture_default_str();
  sub->add_option("--domain", o->domain, "DDS domain id")
      ->envname("GAITCAST_DDS_DOMAIN")->check(CLI::Range(0, 232))->capture_default_str();
  sub->add_option("--profiles-file", o->profiles_file,
                  "Fast DDS XML profiles file (default: $FASTRTPS_DEFAULT_PROFILES_FILE)");
  sub->add_option("--profile", o->profile,
                  "Participant profile in it (default: loopback-only QoS)")
      ->envname("GAITCAST_DDS_PROFILE");
  return [o]() { return run_record(*o); };
}

}  // namespace gaitcast::cli
