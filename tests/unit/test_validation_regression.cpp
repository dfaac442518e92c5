// Real-data regression (issue 4): LOSO on four cmu-walk subjects stays within tolerances
// recorded from a good run (docs/validation.md, "Regression test"). Skips without ../shared.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "validation/report.hpp"
#include "validation/validation.hpp"

namespace gaitcast::validation {
namespace {

const std::string kCmu = std::string(GAITCAST_SHARED_DIR) + "/data/cmu-walk";

// Recorded from a good run (00e85ae, 2026-12-13, causal input, the estimator's defaults):
// instants 6996, knee velocity std 6.74 / 8.99 / 12.57 %, knee angle std 6.71 / 11.32 / 11.50 %,
// phase RMSE 1.28 %, IC median -9.4 ms (IQR 16.3), TO median 14.2 ms (IQR 26.4), coverage angle
// 0.875, velocity 0.918, latent/mean-only knee velocity std ratio at A 0.83. Limits: about 25 %
// above each spread (coverage: 0.1 below), so tuning that improves things passes and a
// regression (trials that never lock, an over-eager process-noise boost, miscalibrated
// variances) fails. An earlier run (Table II process noise, absolute NIS threshold) recorded
// 8.82 / 19.61 / 28.19 % and would now fail.
struct Limits {
  int min_instants = 6500;
  double knee_velocity_std[3] = {8.5, 11.5, 16.0};
  double knee_angle_std[3] = {8.5, 14.5, 14.5};
  double phase_rmse_pct = 1.6;
  double ic_abs_median_ms = 14.0, ic_iqr_ms = 21.0;
  double to_abs_median_ms = 20.0, to_iqr_ms = 33.0;
  double min_coverage_angle = 0.77, min_coverage_velocity = 0.82;
  double max_coverage = 0.985;  // calibrated (G10): wider intervals than needed fail too
  double max_ratio_knee_velocity_a = 1.0;  // the latent variables must help (paper Fig. 7)
};

double at(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; }

TEST(ValidationRegression, LosoOnFourCmuSubjects) {
  if (!std::filesystem::exists(kCmu)) GTEST_SKIP() << kCmu << " not found: skipping";
  const Dataset all = load_dataset({kCmu});
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < all.trials.size(); ++i) {
    const std::string& s = all.trials[i].subject_id;
    if (s == "cmu07" || s == "cmu08" || s == "cmu38" || s == "cmu39") keep.push_back(i);
  }
  ASSERT_EQ(keep.size(), 31u) << "cmu-walk changed: the tolerances below were recorded on 31 trials";
  ValidationConfig cfg;
  cfg.jobs = 2;
  const nlohmann::json m = metrics_json(run_loso(subset(all, keep), cfg));
  const auto& kv = m["trajectory"]["knee"]["velocity"];
  const auto& ka = m["trajectory"]["knee"]["angle"];
  const auto& ev = m["events"];
  std::printf("instants %d, knee vel std %.2f/%.2f/%.2f, knee angle std %.2f/%.2f/%.2f, phase %.2f, IC %.1f/%.1f, "
              "TO %.1f/%.1f, cov angle %.3f vel %.3f ev %.3f, ratio knee vel A %.2f\n",
              m["instants"].get<int>(), at(kv["0.1"]["std_pct"]), at(kv["0.5"]["std_pct"]), at(kv["1.0"]["std_pct"]),
              at(ka["0.1"]["std_pct"]), at(ka["0.5"]["std_pct"]), at(ka["1.0"]["std_pct"]), at(m["phase_rmse_pct"]),
              at(ev["IC"]["median_ms"]), at(ev["IC"]["iqr_ms"]), at(ev["TO"]["median_ms"]), at(ev["TO"]["iqr_ms"]),
              at(m["interval_coverage_95"]["angle"]), at(m["interval_coverage_95"]["velocity"]),
              at(m["interval_coverage_95"]["events"]),
              at(m["ratios_latent_over_baseline"]["trajectory_std"]["knee"]["velocity"]["0.1"]));
  // Every trial locks on (the start-up bug of docs/validation.md made 24 of 69 never lock).
  EXPECT_FALSE(m["excluded"].contains("trials_never_locked"));
  EXPECT_FALSE(m["excluded"].contains("instants_not_locked_initializing"));
  const Limits lim;
  EXPECT_EQ(m["subjects"], 4);
  EXPECT_GE(m["instants"].get<int>(), lim.min_instants);
  const char* h[3] = {"0.1", "0.5", "1.0"};
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(at(kv[h[i]]["std_pct"]), lim.knee_velocity_std[i]) << h[i];
    EXPECT_LE(at(ka[h[i]]["std_pct"]), lim.knee_angle_std[i]) << h[i];
    EXPECT_LE(std::abs(at(kv[h[i]]["mean_pct"])), 5.0) << "near-unbiased: " << h[i];
  }
  EXPECT_LE(at(m["phase_rmse_pct"]), lim.phase_rmse_pct);
  EXPECT_LE(std::abs(at(ev["IC"]["median_ms"])), lim.ic_abs_median_ms);
  EXPECT_LE(at(ev["IC"]["iqr_ms"]), lim.ic_iqr_ms);
  EXPECT_LE(std::abs(at(ev["TO"]["median_ms"])), lim.to_abs_median_ms);
  EXPECT_LE(at(ev["TO"]["iqr_ms"]), lim.to_iqr_ms);
  EXPECT_GE(at(m["interval_coverage_95"]["angle"]), lim.min_coverage_angle);
  EXPECT_GE(at(m["interval_coverage_95"]["velocity"]), lim.min_coverage_velocity);
  for (const char* k : {"angle", "velocity", "events"}) EXPECT_LE(at(m["interval_coverage_95"][k]), lim.max_coverage) << k;
  EXPECT_LE(at(m["ratios_latent_over_baseline"]["trajectory_std"]["knee"]["velocity"]["0.1"]),
            lim.max_ratio_knee_velocity_a);
}

}  // namespace
}  // namespace gaitcast::validation
