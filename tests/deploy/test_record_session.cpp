// RecordSession (services/cli/record_session.hpp): from a live-like sample stream to trials
// that the training loader accepts — uniform grid, gaps bridged or split, bad samples dropped
// and counted — and what load_dataset does with a recording that has no events.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "data/trial_io.hpp"
#include "record_session.hpp"

namespace gaitcast::record {
namespace {

namespace fs = std::filesystem;

double angle(int c, double t) { return 0.1 * c + 0.5 * std::sin(2.0 * kPi * t + c); }

JointSample sample(std::uint64_t seq, std::int64_t stamp_ns) {
  JointSample s;
  s.seq = seq;
  s.stamp_ns = stamp_ns;
  const double t = static_cast<double>(stamp_ns) * 1e-9;
  for (int c = 0; c < kChannels; ++c) {
    s.angle_rad[static_cast<std::size_t>(c)] = angle(c, t);
    s.angle_valid[static_cast<std::size_t>(c)] = true;
  }
  return s;
}

RecordSettings settings() {
  RecordSettings s;
  s.file_subject = "rec1";
  s.session = "rec20260101T000000";
  return s;
}

struct Collected {
  std::vector<Trial> trials;
  std::vector<std::int64_t> first;
  RecordSession::TrialSink sink() {
    return [this](Trial&& t, std::int64_t first_ns, std::int64_t) {
      trials.push_back(std::move(t));
      first.push_back(first_ns);
    };
  }
};

constexpr std::int64_t kT0 = 5'000'000'000;  // stamps start at 5 s on the source clock
constexpr std::int64_t kPeriod = 10'000'000;  // 100 Hz

TEST(RecordSession, UniformStreamBecomesOneTrialWithTheSampleValues) {
  Collected out;
  RecordSession session(settings(), out.sink());
  for (std::uint64_t i = 0; i < 300; ++i) session.add(sample(i + 1, kT0 + static_cast<std::int64_t>(i) * kPeriod));
  session.finish();
  ASSERT_EQ(out.trials.size(), 1u);
  const Trial& t = out.trials[0];
  EXPECT_EQ(t.trial_name, "rec1_rec20260101T000000-01");
  EXPECT_EQ(t.subject_id, "rec1");
  EXPECT_NEAR(t.rate_hz, 100.0, 1e-9);
  ASSERT_EQ(t.samples(), 300);
  EXPECT_DOUBLE_EQ(t.time_s(0), 0.0);  // seconds since the session's first sample
  EXPECT_NEAR(t.time_s(299), 2.99, 1e-9);
  for (Eigen::Index r = 0; r < t.samples(); r += 37) {
    for (int c = 0; c < kChannels; ++c) {
      EXPECT_NEAR(t.angles_rad(r, c), angle(c, 5.0 + 0.01 * static_cast<double>(r)), 1e-9);
    }
  }
  EXPECT_EQ(session.counters().rows, 300u);
  EXPECT_EQ(session.counters().interpolated, 0u);
  EXPECT_EQ(session.t0_stamp_ns(), kT0);
}

TEST(RecordSession, JitteredStampsAreResampledOntoAUniformGridTheReaderAccepts) {
  Collected out;
  RecordSession session(settings(), out.sink());
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::int64_t> jitter(-400'000, 400'000);  // +-0.4 ms of 10 ms
  for (std::uint64_t i = 0; i < 400; ++i) {
    session.add(sample(i + 1, kT0 + static_cast<std::int64_t>(i) * kPeriod + jitter(rng)));
  }
  session.finish();
  ASSERT_EQ(out.trials.size(), 1u);
  Trial t = out.trials[0];
  EXPECT_NEAR(t.rate_hz, 100.0, 5.0);
  // The written file passes the training reader's uniform-time check (0.1 % of dt).
  const fs::path dir = fs::temp_directory_path() / ("gaitcast_rec_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  t.events = {{0.5, Leg::Left, GaitEvent::IC}, {1.5, Leg::Left, GaitEvent::IC},
              {1.0, Leg::Right, GaitEvent::IC}, {2.0, Leg::Right, GaitEvent::IC}};
  write_trial_csv(t, dir.string());
  const Trial back = read_trial((dir / (t.trial_name + ".csv")).string());
  EXPECT_EQ(back.samples(), t.samples());
  EXPECT_EQ(back.events.size(), 4u);
  // Linear interpolation of a 1 Hz sinusoid between 10 ms samples: error << 0.1 degree.
  for (Eigen::Index r = 1; r + 1 < back.samples(); r += 29) {
    const double ts = static_cast<double>(session.t0_stamp_ns()) * 1e-9 + back.time_s(r);
    for (int c = 0; c < kChannels; ++c) EXPECT_NEAR(back.angles_rad(r, c), angle(c, ts), 2e-3);
  }
  fs::remove_all(dir);
}

TEST(RecordSession, ShortGapsAreBridgedLongGapsSplit) {
  Collected out;
  RecordSession session(settings(), out.sink());
  std::uint64_t seq = 0;
  std::int64_t stamp = kT0;
  auto emit = [&](int n, int drop_every) {
    for (int i = 0; i < n; ++i) {
      ++seq;
      stamp += kPeriod;
      if (drop_every > 0 && seq % static_cast<std::uint64_t>(drop_every) == 0) continue;  // lost
      session.add(sample(seq, stamp));
    }
  };
  emit(200, 7);            // 2 s, every 7th sample lost: bridged
  seq += 30;               // 0.3 s nothing: split
  stamp += 30 * kPeriod;
  emit(150, 0);            // 1.5 s clean
  seq += 30;
  stamp += 30 * kPeriod;
  emit(50, 0);             // 0.5 s: shorter than min_trial_s, discarded
  session.finish();
  ASSERT_EQ(out.trials.size(), 2u);
  const auto& c = session.counters();
  EXPECT_EQ(c.splits, 2u);
  EXPECT_EQ(c.seq_missing, 28u + 30u + 30u);  // 28 of the first 200 lost, then two gaps of 30
  EXPECT_GT(c.interpolated, 20u);
  EXPECT_EQ(c.short_discarded, 50u);
  EXPECT_EQ(out.trials[1].trial_name, "rec1_rec20260101T000000-02");
  // Both on the session's time axis: the second trial starts after the first and the gap.
  EXPECT_GT(out.trials[1].time_s(0), out.trials[0].time_s(out.trials[0].samples() - 1) + 0.3);
  EXPECT_NEAR(out.trials[0].rate_hz, 100.0, 1e-6);  // median interval ignores the gaps
}

TEST(RecordSession, DuplicatesReorderedAndInvalidSamplesAreDroppedAndCounted) {
  Collected out;
  RecordSession session(settings(), out.sink());
  for (std::uint64_t i = 0; i < 200; ++i) {
    const std::int64_t stamp = kT0 + static_cast<std::int64_t>(i) * kPeriod;
    JointSample s = sample(i + 1, stamp);
    if (i == 50) s.angle_valid[1] = false;                             // encoder fault
    if (i == 60) s.angle_rad[4] = std::numeric_limits<double>::quiet_NaN();
    session.add(s);
    if (i == 70) session.add(s);                                        // duplicate
    if (i == 80) session.add(sample(i, stamp - kPeriod));               // late, reordered
  }
  session.finish();
  ASSERT_EQ(out.trials.size(), 1u);
  const auto& c = session.counters();
  EXPECT_EQ(c.received, 202u);
  EXPECT_EQ(c.invalid, 2u);
  EXPECT_EQ(c.not_increasing, 2u);
  EXPECT_EQ(c.accepted, 198u);
  EXPECT_EQ(c.interpolated, 2u);  // the rows at the two dropped samples
  for (Eigen::Index r = 0; r < out.trials[0].samples(); ++r) {
    for (int c2 = 0; c2 < kChannels; ++c2) ASSERT_TRUE(std::isfinite(out.trials[0].angles_rad(r, c2)));
  }
}

TEST(RecordSession, LongRecordingsAreCutIntoTrials) {
  Collected out;
  RecordSettings s = settings();
  s.max_trial_s = 2.0;
  RecordSession session(s, out.sink());
  for (std::uint64_t i = 0; i < 550; ++i) session.add(sample(i + 1, kT0 + static_cast<std::int64_t>(i) * kPeriod));
  session.finish();
  EXPECT_EQ(out.trials.size(), 3u);  // 2 s + 2 s + the remaining 1.47 s
  EXPECT_EQ(session.counters().splits, 0u);
  EXPECT_EQ(session.counters().short_discarded, 0u);
}

TEST(RecordSession, SettingsAreChecked) {
  RecordSettings s = settings();
  s.file_subject = "has_underscore";
  EXPECT_THROW(validate(s), std::invalid_argument);
  s = settings();
  s.rate_hz = 5.0;
  EXPECT_THROW(validate(s), std::invalid_argument);
  s = settings();
  s.min_trial_s = 0.1;
  EXPECT_THROW(validate(s), std::invalid_argument);
  EXPECT_NO_THROW(validate(settings()));
}

TEST(RecordSession, TrainingRejectsARecordingWithoutEventsAndSaysWhy) {
  // Why `gaitcast record` writes no events file when it has no events source: the loader then
  // names the missing file, instead of accepting the trial or calling it "too short".
  const fs::path dir = fs::temp_directory_path() / ("gaitcast_rec_ev_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Collected out;
  RecordSession session(settings(), out.sink());
  for (std::uint64_t i = 0; i < 300; ++i) session.add(sample(i + 1, kT0 + static_cast<std::int64_t>(i) * kPeriod));
  session.finish();
  ASSERT_EQ(out.trials.size(), 1u);
  write_trial_csv(out.trials[0], dir.string());
  const fs::path events = dir / (out.trials[0].trial_name + "_events.csv");
  // An empty events file: rejected, with a message about strides.
  try {
    load_dataset({dir.string()});
    FAIL() << "a trial without events was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("IC"), std::string::npos) << e.what();
  }
  // No events file (what `gaitcast record` leaves): rejected, naming the events file.
  fs::remove(events);
  try {
    load_dataset({dir.string()});
    FAIL() << "a trial without events file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("_events.csv"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gaitcast::record
