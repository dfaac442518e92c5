// Very slow walking (docs/method.md G12): strides of 2.7-3.6 s are kept by training, and a model
// that has seen them tracks such a walker, while Table II's v >= 0.4 Hz would clip it. Synthetic
// subjects with known truth (the generator's stride time is a subject parameter); no ../shared.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "data/synth.hpp"
#include "trial_fixtures.hpp"
#include "validation/report.hpp"
#include "validation/validation.hpp"

namespace gaitcast::validation {
namespace {

/// The generator's preferred stride stops at 2.5 s; slower walking (T = preferred / sqrt(ratio))
/// comes from the speed ratio.
void write_walk(const std::string& dir, const std::string& id, double preferred_s, double speed_ratio,
                std::uint64_t seed) {
  SynthSubject s = random_subject(id, seed);
  s.preferred_stride_s = preferred_s;
  SynthConfig cfg;
  cfg.speed_ratio = speed_ratio;
  cfg.duration_s = 12.0 * preferred_s / std::sqrt(speed_ratio);
  cfg.seed = seed;
  write_synth_trial(synthesize_walk(s, cfg), dir);
}

nlohmann::json run(const GaitModel& model, const Dataset& data) {
  ValidationConfig cfg;
  cfg.jobs = 2;
  return metrics_json(run_fixed_model(data, std::make_shared<const GaitModel>(model), cfg));
}

TEST(SlowWalking, AModelThatSawSlowStridesTracksA3sStride) {
  const test::TempFolder normal_dir, slow_dir, test_dir;
  write_walk(normal_dir.path().string(), "norm1", 1.0, 1.0, 11);
  write_walk(normal_dir.path().string(), "norm2", 1.1, 1.0, 12);
  write_walk(normal_dir.path().string(), "norm3", 1.2, 1.0, 13);
  write_walk(slow_dir.path().string(), "slow1", 2.3, 0.6, 14);   // 2.97 s strides
  write_walk(slow_dir.path().string(), "slow2", 2.5, 0.55, 15);  // 3.37 s
  write_walk(test_dir.path().string(), "new", 2.4, 0.6, 99);     // 3.10 s
  TrainingConfig tc;
  tc.modes = 3;
  const GaitModel with_slow = train_model(load_dataset({normal_dir.path().string(), slow_dir.path().string()}), tc);
  const GaitModel normal_only = train_model(load_dataset({normal_dir.path().string()}), tc);
  EXPECT_GT(with_slow.stats().stride_time_max_s, 3.2);  // 2.8 and 3.4 s strides kept (limit 4 s)
  const Dataset test = load_dataset({test_dir.path().string()});
  const nlohmann::json good = run(with_slow, test), clipped = run(normal_only, test);
  std::printf("phase RMSE %.2f %% (trained with slow strides) vs %.2f %% (normal speeds only)\n",
              good["phase_rmse_pct"].get<double>(), clipped["phase_rmse_pct"].get<double>());
  EXPECT_LT(good["phase_rmse_pct"].get<double>(), 3.0);
  for (const auto& [ev, e] : good["events"].items()) EXPECT_EQ(e["outliers_over_1s"], 0) << ev;
  EXPECT_GT(clipped["phase_rmse_pct"].get<double>(), 2.0 * good["phase_rmse_pct"].get<double>());
}

}  // namespace
}  // namespace gaitcast::validation
