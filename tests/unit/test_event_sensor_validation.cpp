// gaitcast validate with a simulated foot sensor (docs/method.md G8, G9) and leave one data set
// out, on synthetic subjects (known truth; no ../shared).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "data/synth.hpp"
#include "trial_fixtures.hpp"
#include "validation/lodo.hpp"
#include "validation/report.hpp"
#include "validation/validation.hpp"

namespace gaitcast::validation {
namespace {

void write_subjects(const std::string& dir, const std::vector<std::string>& ids, double duration_s, std::uint64_t seed) {
  for (const std::string& id : ids) {
    SynthConfig cfg;
    cfg.duration_s = duration_s;
    cfg.seed = seed;
    write_synth_trial(synthesize_walk(random_subject(id, seed), cfg), dir);
  }
}

struct Fixture {
  test::TempFolder train_dir, test_dir;
  std::shared_ptr<const GaitModel> model;
  Dataset test_data;
  Fixture() {
    write_subjects(train_dir.path().string(), {"synthA", "synthB", "synthC", "synthD"}, 30.0, 5);
    TrainingConfig tc;
    tc.modes = 4;
    model = std::make_shared<const GaitModel>(train_model(load_dataset({train_dir.path().string()}), tc));
    write_subjects(test_dir.path().string(), {"synthX", "synthY"}, 40.0, 9);
    test_data = load_dataset({test_dir.path().string()});
  }
};

ValidationConfig with_sensor(double false_rate_hz) {
  ValidationConfig cfg;
  cfg.jobs = 2;
  cfg.run.event_sensor.events = {GaitEvent::IC, GaitEvent::TO};
  cfg.run.event_sensor.delay_s = 0.010;
  cfg.run.event_sensor.jitter_s = 0.005;
  cfg.run.event_sensor.miss = 0.05;
  cfg.run.event_sensor.false_rate_hz = false_rate_hz;
  return cfg;
}

TEST(EventSensorValidation, SensedEventsAreUsedAndRecorded) {
  const Fixture f;
  ValidationConfig off;
  off.jobs = 2;
  const ValidationResult without = run_fixed_model(f.test_data, f.model, off);
  const ValidationResult with = run_fixed_model(f.test_data, f.model, with_sensor(0.0));
  const auto& se = with.latent.sensed_events;
  ASSERT_GT(se.at("reported"), 100);
  EXPECT_GT(se.at("accepted"), 0.9 * static_cast<double>(se.at("reported")));  // a clean sensor is used
  EXPECT_EQ(se.at("reported_false"), 0);
  // The sensor anchors the phase to the recorded ICs: no worse, and the IC median stays small.
  EXPECT_LE(with.latent.main.phase_rmse_pct(), without.latent.main.phase_rmse_pct() * 1.05);
  const auto ic = summarize_event_errors(with.latent.main.event_errors_ms(1, GaitEvent::IC));
  EXPECT_LT(std::abs(ic.median_ms), 15.0);
  EXPECT_EQ(ic.outliers_over_1s, 0);

  const nlohmann::json m = metrics_json(with);
  const auto& es = m["config"]["event_sensor"];
  EXPECT_EQ(es["events"], nlohmann::json::array({"IC", "TO"}));
  EXPECT_DOUBLE_EQ(es["delay_ms"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(es["jitter_ms"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(es["miss"].get<double>(), 0.05);
  EXPECT_TRUE(metrics_json(without)["config"]["event_sensor"].is_null());
}

TEST(EventSensorValidation, FalseContactsAreRejectedAndCannotMakeItDiverge) {
  const Fixture f;
  const ValidationResult clean = run_fixed_model(f.test_data, f.model, with_sensor(0.0));
  const ValidationResult noisy = run_fixed_model(f.test_data, f.model, with_sensor(1.0));  // 1 false report/s/leg
  const auto& se = noisy.latent.sensed_events;
  ASSERT_GT(se.at("reported_false"), 100);
  const auto count = [&](const char* k) { return se.count(k) ? se.at(k) : 0; };
  EXPECT_GT(count("inconsistent") + count("implausible"), se.at("reported_false") / 2);
  EXPECT_EQ(noisy.latent.reinitializations, clean.latent.reinitializations);
  EXPECT_LT(noisy.latent.main.phase_rmse_pct(), clean.latent.main.phase_rmse_pct() + 1.0);
}

TEST(Lodo, EachDataSetIsHeldOutOnceAndNeverTrainsItsOwnModel) {
  const test::TempFolder a, b, c;
  write_subjects(a.path().string(), {"labA1", "labA2"}, 20.0, 1);
  write_subjects(b.path().string(), {"labB1", "labB2"}, 20.0, 2);
  write_subjects(c.path().string(), {"labC1"}, 20.0, 3);
  std::vector<NamedDataset> sets = {{"a", load_dataset({a.path().string()})},
                                    {"b", load_dataset({b.path().string()})},
                                    {"c", load_dataset({c.path().string()})}};
  ValidationConfig cfg;
  cfg.training.modes = 3;
  cfg.jobs = 2;
  const auto folds = run_lodo(sets, cfg);
  ASSERT_EQ(folds.size(), 3u);
  for (const LodoFold& f : folds) {
    EXPECT_EQ(f.trained_on.size(), 2u);
    ASSERT_EQ(f.result.folds.size(), 1u);
    const std::string prefix = "lab" + std::string(1, static_cast<char>(std::toupper(f.held_out[0])));
    for (const std::string& p : f.result.folds[0].training_files)
      EXPECT_EQ(std::filesystem::path(p).filename().string().rfind(prefix, 0), std::string::npos) << p;
    EXPECT_GT(f.result.latent.main.instants, 0) << f.held_out;
  }
  const nlohmann::json j = lodo_json(folds);
  EXPECT_EQ(j["protocol"], "lodo");
  EXPECT_EQ(j["data_sets"].size(), 3u);
  EXPECT_EQ(j["data_sets"]["b"]["trained_on"], nlohmann::json::array({"a", "c"}));
  const test::TempFolder out;
  write_lodo_outputs(folds, out.path().string());
  for (const char* f : {"metrics.json", "report.md", "a/metrics.json", "c/report.md"})
    EXPECT_TRUE(std::filesystem::exists(out.path() / f)) << f;
  EXPECT_THROW(run_lodo({sets[0]}, cfg), std::invalid_argument);
  EXPECT_THROW(run_lodo({sets[0], sets[0]}, cfg), std::invalid_argument);
}

}  // namespace
}  // namespace gaitcast::validation
