// `gaitcast adapt` reads what `gaitcast record` writes: the folder is produced here by the same
// DDS-free RecordSession and write_trial_csv that cmd_record.cpp uses, with the events log on
// the source clock cut to each trial and shifted to its axis as cmd_record.cpp does, plus its
// .recording.json note; a lost stretch of samples splits the recording into two trials.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "adaptation_fixtures.hpp"
#include "data/trial_io.hpp"
#include "record_session.hpp"
#include "trial_fixtures.hpp"

namespace gaitcast {
namespace {

using namespace adaptation_test;

constexpr std::int64_t kSourceT0Ns = 1'000'000'000'000;  // source monotonic clock at the walk's t = 0

void write_recording(const SynthTrial& walk, const std::string& dir) {
  record::RecordSettings rs;
  rs.file_subject = "target";
  rs.session = "rec20261218T120000";
  record::RecordSession session(rs, [&](Trial&& trial, std::int64_t first_ns, std::int64_t t0_ns) {
    // cmd_record.cpp events_for(): source-clock events within the trial, on its time axis.
    const double shift = static_cast<double>(t0_ns - kSourceT0Ns) * 1e-9;
    for (EventMark e : walk.trial.events) {
      e.time_s -= shift;
      if (e.time_s >= trial.time_s(0) && e.time_s <= trial.time_s(trial.samples() - 1)) trial.events.push_back(e);
    }
    write_trial_csv(trial, dir);
    std::ofstream(std::filesystem::path(dir) / (trial.trial_name + ".recording.json"))
        << "{\"subject_id\": \"target\", \"t0_stamp_ns\": " << t0_ns << ", \"first_stamp_ns\": " << first_ns << "}\n";
  });
  const Trial& t = walk.trial;
  for (Eigen::Index i = 0; i < t.samples(); ++i) {
    if (t.time_s(i) > 5.0 && t.time_s(i) < 5.2) continue;  // lost: longer than max_gap_s, splits
    record::JointSample s;
    s.seq = static_cast<std::uint64_t>(i);
    s.stamp_ns = kSourceT0Ns + static_cast<std::int64_t>(std::llround(t.time_s(i) * 1e9));
    for (int c = 0; c < kChannels; ++c) {
      s.angle_rad[static_cast<std::size_t>(c)] = t.angles_rad(i, c);
      s.angle_valid[static_cast<std::size_t>(c)] = true;
    }
    session.add(s);
  }
  session.finish();
  ASSERT_EQ(session.counters().trials, 2u);
}

TEST(AdaptationRecord, AdaptsFromARecordFolder) {
  const test::TempFolder dir;
  SynthConfig cfg = walk_config(12.0, 21, "calib");
  const SynthTrial walk = synthesize_walk(unusual_subject(), cfg);
  write_recording(walk, dir.path().string());

  const Dataset data = load_dataset({dir.path().string()});
  ASSERT_EQ(data.trials.size(), 2u) << data.report.summary();
  EXPECT_EQ(data.report.rejected(), 0u) << data.report.summary();  // .recording.json is no candidate
  AdaptationReport rep;
  const GaitModel& generic = generic_model();
  const GaitModel adapted = adapt_model(generic, {"generic.json", "00"}, data, AdaptationConfig{}, &rep);
  EXPECT_GE(rep.strides(), 12) << rep.summary();

  // Same strides, same result as adapting from the walk itself (minus the lost stretch's strides):
  // the TO mean moves from the population's towards this subject's.
  Dataset direct;
  direct.trials.push_back(walk.trial);
  const GaitModel from_walk = adapt_model(generic, {}, direct, AdaptationConfig{});
  const double to_g = generic.mean_event_phase(GaitEvent::TO);
  const double to_w = from_walk.mean_event_phase(GaitEvent::TO), to_r = adapted.mean_event_phase(GaitEvent::TO);
  EXPECT_GT(std::abs(to_w - to_g), 0.02);
  EXPECT_LT(std::abs(to_r - to_w), 0.25 * std::abs(to_w - to_g));
  ASSERT_TRUE(adapted.provenance().adapted_from.has_value());
  int files_with_strides = 0;
  for (const auto& f : adapted.provenance().files) {
    EXPECT_EQ(f.sha256.size(), 64u) << f.path;
    files_with_strides += f.strides > 0 ? 1 : 0;
  }
  EXPECT_EQ(files_with_strides, 2);
}

TEST(AdaptationRecord, RecordFolderWithoutEventsHasNoStrides) {
  // `record` without --events writes no events file: load_dataset rejects the trials, so adapt
  // (like train) has nothing to use and says why.
  const test::TempFolder dir;
  write_recording(synthesize_walk(unusual_subject(), walk_config(12.0, 21, "calib")), dir.path().string());
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    if (e.path().string().find("_events.csv") != std::string::npos) std::filesystem::remove(e.path());
  try {
    load_dataset({dir.path().string()});
    FAIL() << "a folder without events must not load";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("events file not found"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gaitcast
