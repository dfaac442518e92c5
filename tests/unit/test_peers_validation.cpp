// The peers inside `gaitcast validate` (docs/validation.md, "Peer baselines"): fitted per fold,
// scored with gaitcast's code, reported under `peers`, and without effect on gaitcast's numbers.
// Synthetic subjects only: needs no ../shared.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "data/synth.hpp"
#include "trial_fixtures.hpp"
#include "validation/report.hpp"
#include "validation/validation.hpp"

namespace gaitcast::validation {
namespace {

using nlohmann::json;

Dataset synthetic_dataset(const test::TempFolder& dir) {
  for (const char* id : {"psyn1", "psyn2", "psyn3"})
    for (int k = 1; k <= 2; ++k) {
      SynthConfig cfg;
      cfg.duration_s = 15.0;
      cfg.seed = static_cast<std::uint64_t>(k);
      cfg.trial_suffix = "walk" + std::to_string(k);
      write_synth_trial(synthesize_walk(random_subject(id, 5), cfg), dir.path().string());
    }
  return load_dataset({dir.path().string()});
}

ValidationConfig small_config() {
  ValidationConfig cfg;
  cfg.training.modes = 3;
  cfg.jobs = 2;
  return cfg;
}

class PeersInValidation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempFolder();
    data_ = new Dataset(synthetic_dataset(*dir_));
    with_ = new ValidationResult(run_loso(*data_, small_config()));
  }
  static void TearDownTestSuite() {
    delete with_;
    delete data_;
    delete dir_;
  }
  static test::TempFolder* dir_;
  static Dataset* data_;
  static ValidationResult* with_;
};
test::TempFolder* PeersInValidation::dir_ = nullptr;
Dataset* PeersInValidation::data_ = nullptr;
ValidationResult* PeersInValidation::with_ = nullptr;

TEST_F(PeersInValidation, EveryPeerIsScoredAndReported) {
  const json m = metrics_json(*with_);
  ASSERT_TRUE(m.contains("peers"));
  const json& p = m["peers"];
  EXPECT_FALSE(p.contains("not_run"));
  ASSERT_EQ(p["fits"].size(), 3u);
  for (const json& f : p["fits"]) EXPECT_FALSE(f.contains("failure")) << f.dump();
  for (const char* name : {"timer", "adaptive_oscillator"}) {
    ASSERT_TRUE(p.contains(name)) << name;
    const json& pe = p[name];
    for (const char* ev : {"IC", "FF", "HO", "TO"}) {
      ASSERT_TRUE(pe["events"].contains(ev)) << name << " " << ev;
      const json& s = pe["events"][ev];
      EXPECT_GT(s["n"].get<int>(), 10) << name << " " << ev;
      for (const char* k : {"median_ms", "q25_ms", "q75_ms", "outliers_over_1s"}) EXPECT_TRUE(s[k].is_number()) << k;
      EXPECT_LT(std::abs(s["median_ms"].get<double>()), 60.0) << name << " " << ev;
      EXPECT_TRUE(pe["ratios_gaitcast_over_peer"]["events_iqr"][ev].is_number());
      EXPECT_GT(pe["paired_with_gaitcast"][ev]["n"].get<int>(), 0);
    }
    EXPECT_LT(pe["phase_rmse_pct"].get<double>(), 6.0) << name;
    EXPECT_GT(pe["instants"].get<int>(), 1000) << name;
    EXPECT_TRUE(pe["instants_without_prediction"].is_number());
  }
  // The timer waits for two strides of each leg: those instants are counted, not dropped.
  EXPECT_GT(p["timer"]["warmup_instants_without_prediction"].get<int>() + p["timer"]["instants_without_prediction"].get<int>(), 100);
}

TEST_F(PeersInValidation, GaitcastNumbersDoNotDependOnThePeers) {
  ValidationConfig cfg = small_config();
  cfg.peers.enabled = false;
  const ValidationResult without = run_loso(*data_, cfg);
  const json a = metrics_json(*with_), b = metrics_json(without);
  for (const char* k : {"events", "trajectory", "phase_rmse_pct", "baseline", "excluded", "instants"}) {
    json x = a[k], y = b[k];
    if (x.is_object()) x.erase("step_time_us"), x.erase("step_time_us_tracking"), y.erase("step_time_us"), y.erase("step_time_us_tracking");
    EXPECT_EQ(x, y) << k;
  }
  EXPECT_EQ(b["peers"]["not_run"], "disabled (--no-peers)");
}

// With a simulated foot sensor the peers get exactly gaitcast's reports (misses and false
// reports included: the same draws), and the timer, timing from sensed ICs and TOs of a
// sensor that misses nothing, predicts those events to within the sensor's jitter.
TEST_F(PeersInValidation, SensedEventsAreThoseGaitcastGets) {
  ValidationConfig cfg = small_config();
  cfg.run.event_sensor.events = {GaitEvent::IC, GaitEvent::TO};
  cfg.run.event_sensor.delay_s = 0.02;
  cfg.run.event_sensor.jitter_s = 0.005;
  cfg.run.event_sensor.miss = 0.2;
  cfg.run.event_sensor.false_rate_hz = 0.3;
  const json m = metrics_json(run_loso(*data_, cfg));
  const json& p = m["peers"];
  EXPECT_EQ(p["sensor_kinds"], json::array({"IC", "TO"}));
  const std::int64_t reported = m["sensed_events"]["reported"].get<std::int64_t>();
  EXPECT_GT(reported, 50);
  for (const char* name : {"timer", "adaptive_oscillator"}) {
    EXPECT_EQ(p[name]["sensed_events"]["reported"].get<std::int64_t>(), reported) << name;
    EXPECT_GT(p[name]["sensed_events"]["delivered"].get<std::int64_t>(), reported * 9 / 10) << name;
  }

  cfg.run.event_sensor.miss = 0.0;
  cfg.run.event_sensor.false_rate_hz = 0.0;
  const json clean = metrics_json(run_loso(*data_, cfg))["peers"]["timer"];
  for (const char* ev : {"IC", "TO"}) {
    EXPECT_GT(clean["events"][ev]["n"].get<int>(), 10) << ev;
    EXPECT_LT(std::abs(clean["events"][ev]["median_ms"].get<double>()), 25.0) << ev;
  }
  EXPECT_LT(clean["phase_rmse_pct"].get<double>(), 4.0);
}

TEST_F(PeersInValidation, ReportTableAndCsv) {
  const test::TempFolder out;
  write_outputs(*with_, out.path().string());
  std::ifstream md(out.path() / "report.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("## Peer baselines"), std::string::npos);
  EXPECT_NE(ss.str().find("| adaptive_oscillator |"), std::string::npos);
  std::ifstream csv(out.path() / "peers.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) rows += line.rfind("timer,", 0) == 0 || line.rfind("adaptive_oscillator,", 0) == 0;
  EXPECT_EQ(rows, 8);  // 2 peers x 4 events
}

TEST_F(PeersInValidation, FixedModelSaysWhyThePeersDidNotRun) {
  TrainingConfig tc;
  tc.modes = 3;
  auto model = std::make_shared<const GaitModel>(train_model(*data_, tc));
  ValidationConfig cfg = small_config();
  const ValidationResult res = run_fixed_model(subset(*data_, {0}), model, cfg);
  const json m = metrics_json(res);
  EXPECT_TRUE(m["peers"]["not_run"].is_string());
  EXPECT_FALSE(m["peers"].contains("timer"));
  // With training trials for the peers (--peer-train-data) they are fitted once and run.
  cfg.peers.fixed_model_training = std::make_shared<const Dataset>(subset(*data_, {2, 3, 4, 5}));
  const json m2 = metrics_json(run_fixed_model(subset(*data_, {0}), model, cfg));
  EXPECT_FALSE(m2["peers"].contains("not_run"));
  EXPECT_EQ(m2["peers"]["fits"].size(), 1u);
  EXPECT_GT(m2["peers"]["adaptive_oscillator"]["events"]["IC"]["n"].get<int>(), 5);
}

}  // namespace
}  // namespace gaitcast::validation
