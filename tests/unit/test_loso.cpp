// The LOSO protocol (issue 4): the held-out subject never reaches training (checked on file
// names), results do not depend on --jobs, and metrics.json has exactly the issue's shape.
// Runs on the project's synthetic subjects, so it needs no ../shared.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "data/synth.hpp"
#include "trial_fixtures.hpp"
#include "validation/report.hpp"
#include "validation/validation.hpp"

namespace gaitcast::validation {
namespace {

using nlohmann::json;

/// Subjects whose ids are prefixes of each other ("synth1" / "synth10"): a split by string prefix
/// instead of by id would leak one into the other's training set.
Dataset synthetic_dataset(const test::TempFolder& dir) {
  for (const char* id : {"synth1", "synth10", "synth2"}) {
    for (int k = 1; k <= 2; ++k) {
      SynthConfig cfg;
      cfg.duration_s = 8.0;
      cfg.rate_hz = 100.0;
      cfg.seed = static_cast<std::uint64_t>(k);
      cfg.trial_suffix = "walk" + std::to_string(k);
      write_synth_trial(synthesize_walk(random_subject(id, 11), cfg), dir.path().string());
    }
  }
  return load_dataset({dir.path().string()});
}

ValidationConfig small_config(int jobs) {
  ValidationConfig cfg;
  cfg.training.modes = 3;
  cfg.jobs = jobs;
  return cfg;
}

TEST(Loso, HeldOutSubjectNeverTrains) {
  const test::TempFolder dir;
  const Dataset data = synthetic_dataset(dir);
  const auto folds = make_loso_folds(data);
  ASSERT_EQ(folds.size(), 3u);
  std::size_t tested = 0;
  for (const Fold& f : folds) {
    EXPECT_EQ(f.test.size(), 2u) << f.held_out;
    for (std::size_t i : f.test) EXPECT_EQ(subject_id_from_path(data.trials[i].path), f.held_out);
    for (std::size_t i : f.train) EXPECT_NE(subject_id_from_path(data.trials[i].path), f.held_out);
    EXPECT_EQ(f.train.size() + f.test.size(), data.trials.size());
    tested += f.test.size();
  }
  EXPECT_EQ(tested, data.trials.size());  // every trial is held out exactly once

  // And the models actually trained per fold saw none of the held-out files.
  const ValidationResult res = run_loso(data, small_config(2));
  ASSERT_EQ(res.folds.size(), 3u);
  for (const Fold& f : res.folds) {
    ASSERT_FALSE(f.training_files.empty());
    for (const std::string& p : f.training_files) {
      EXPECT_NE(subject_id_from_path(p), f.held_out) << p;
      EXPECT_EQ(std::filesystem::path(p).filename().string().rfind(f.held_out + "_", 0), std::string::npos) << p;
    }
  }
  const json m = metrics_json(res);
  for (const json& f : m["folds"]) EXPECT_EQ(f["training_files_of_held_out_subject"], 0);
}

void expect_trajectory_shape(const json& t, const std::string& where) {
  ASSERT_TRUE(t.is_object()) << where;
  for (const char* joint : {"hip", "knee", "ankle"})
    for (const char* sig : {"angle", "velocity", "acceleration", "jerk"})
      for (const char* h : {"0.1", "0.5", "1.0"}) {
        const std::string at = where + "." + joint + "." + sig + "." + h;
        ASSERT_TRUE(t.contains(joint) && t[joint].contains(sig) && t[joint][sig].contains(h)) << at;
        const json& c = t[joint][sig][h];
        EXPECT_TRUE(c["mean_pct"].is_number()) << at;
        EXPECT_TRUE(c["std_pct"].is_number()) << at;
        EXPECT_TRUE(c["n"].is_number_integer()) << at;
        EXPECT_GT(c["n"].get<int>(), 0) << at;
      }
}

void expect_events_shape(const json& e, const std::string& where) {
  ASSERT_TRUE(e.is_object()) << where;
  EXPECT_FALSE(e.empty()) << where;
  for (auto it = e.begin(); it != e.end(); ++it) {
    const std::string at = where + "." + it.key();
    EXPECT_TRUE(it.key() == "IC" || it.key() == "FF" || it.key() == "HO" || it.key() == "TO") << at;
    for (const char* k : {"median_ms", "q25_ms", "q75_ms", "p05_ms", "p95_ms"}) EXPECT_TRUE(it.value()[k].is_number()) << at << k;
    EXPECT_TRUE(it.value()["n"].is_number_integer()) << at;
    EXPECT_TRUE(it.value()["outliers_over_1s"].is_number_integer()) << at;
  }
}

void expect_metrics_shape(const json& m, const std::string& protocol) {
  EXPECT_EQ(m["protocol"], protocol);
  for (const char* k : {"subjects", "trials", "strides", "instants"}) EXPECT_TRUE(m[k].is_number_integer()) << k;
  ASSERT_TRUE(m["excluded"].is_object());
  for (auto it = m["excluded"].begin(); it != m["excluded"].end(); ++it) EXPECT_TRUE(it.value().is_number_integer()) << it.key();
  expect_trajectory_shape(m["trajectory"], "trajectory");
  expect_events_shape(m["events"], "events");
  ASSERT_TRUE(m["baseline"].is_object());
  expect_trajectory_shape(m["baseline"]["trajectory"], "baseline.trajectory");
  expect_events_shape(m["baseline"]["events"], "baseline.events");
  EXPECT_TRUE(m["phase_rmse_pct"].is_number());
  for (const char* k : {"angle", "velocity", "events"}) EXPECT_TRUE(m["interval_coverage_95"][k].is_number()) << k;
  for (const char* k : {"p50", "p99", "max"}) EXPECT_TRUE(m["step_time_us"][k].is_number()) << k;
  for (const char* rule : {"grace", "next-cycle"}) expect_events_shape(m["events_by_rule"][rule], rule);
}

TEST(Loso, MetricsJsonHasTheIssueShapeAndJobsDoNotChangeResults) {
  const test::TempFolder dir, out;
  const Dataset data = synthetic_dataset(dir);
  const ValidationResult one = run_loso(data, small_config(1));
  const ValidationResult two = run_loso(data, small_config(2));
  write_outputs(two, out.path().string());
  std::ifstream f(out.file("metrics.json"));
  const json m = json::parse(f);
  expect_metrics_shape(m, "loso");
  EXPECT_EQ(m["subjects"], 3);
  EXPECT_EQ(m["trials"], 6);
  EXPECT_GT(m["instants"].get<int>(), 1000);
  const json m1 = metrics_json(one);
  EXPECT_EQ(m1["trajectory"], m["trajectory"]);
  EXPECT_EQ(m1["events_by_rule"], m["events_by_rule"]);
  for (const char* name : {"report.md", "trajectory.csv", "event_errors.csv", "event_summary.csv", "ratios.csv",
                           "instants.csv", "fig4_snapshots.csv", "trials.csv"})
    EXPECT_TRUE(std::filesystem::exists(out.file(name))) << name;
}

TEST(Loso, FixedModelProtocolHasTheSameShape) {
  const test::TempFolder dir;
  const Dataset data = synthetic_dataset(dir);
  TrainingConfig tc;
  tc.modes = 3;
  auto model = std::make_shared<const GaitModel>(train_model(data, tc));
  const json m = metrics_json(run_fixed_model(data, model, small_config(1)));
  expect_metrics_shape(m, "fixed-model");
  EXPECT_TRUE(m["folds"].empty());
}

}  // namespace
}  // namespace gaitcast::validation
