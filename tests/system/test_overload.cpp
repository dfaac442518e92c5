// G31 end to end (docs/method.md): a step budget below the offered load makes the estimator
// shed evenly and say so (DEGRADED "overload: shedding ..."), and it stops shedding by itself
// when the load drops. The overload is the budget, not the host's speed: 8 subjects at 100 Hz
// against estimator.max_steps_per_s = 200 (~25 Hz each), then one subject at 100 Hz. Domain 130
// (below the ranges of system_support.hpp). Every wait has a deadline.
#include <algorithm>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

bool overloaded(const msg::ServiceStatus& s) { return s.detail().to_string().rfind("overload: shedding", 0) == 0; }

TEST(Overload, AStepBudgetBelowTheLoadShedsEvenlyAndRecoversWhenTheLoadDrops) {
  Launcher launch(130, "overload");
  Observer observer(130);
  auto prediction = launch.prediction();
  auto estimator = launch.estimator({"--set", "estimator.max_steps_per_s=200"});
  ASSERT_TRUE(observer.wait_for_state_writer(10s)) << estimator->log();
  ASSERT_TRUE(observer.wait_for_events_writer(10s)) << prediction->log();
  auto heavy = launch.bridge({"--synthetic", "8", "--rate", "100", "--duration", "4", "--set", "bridge.wait_for_readers=1",
                              "--set", "bridge.wait_timeout_s=10", "--set", "bridge.stagger_slots=10"});
  EXPECT_TRUE(observer.wait_status("estimator", "main", overloaded, 8s)) << estimator->log();
  EXPECT_EQ(heavy->wait(15s), std::optional<int>(0)) << heavy->log();
  // Evenly: every subject served, none more than twice as often as another (budget / 8 each).
  std::map<std::string, int> fresh;
  for (const auto& s : observer.states()) {
    if (!s.bridging_gap()) ++fresh[s.subject_id().to_string()];
  }
  ASSERT_EQ(fresh.size(), 8u);
  int fewest = INT32_MAX, most = 0;
  for (const auto& [id, n] : fresh) {
    fewest = std::min(fewest, n);
    most = std::max(most, n);
  }
  EXPECT_GE(fewest, 40) << "about 25 Hz for ~4 s each";
  EXPECT_LE(most, 2 * fewest);
  const auto during = observer.status("estimator");
  ASSERT_TRUE(during);
  EXPECT_GT(during->dropped(), 1000u) << "the shed samples are counted";

  // The load drops to one subject at 100 Hz, below the budget: no more shedding.
  auto light = launch.bridge({"--synthetic", "1", "--rate", "100", "--duration", "8", "--set", "synthetic.prefix=light",
                              "--set", "bridge.wait_for_readers=1", "--set", "bridge.wait_timeout_s=10"});
  ASSERT_TRUE(wait_until([&] { return !observer.states("light01").empty(); }, 5s)) << light->log();
  EXPECT_TRUE(observer.wait_status("estimator", "main", [](const msg::ServiceStatus& s) { return !overloaded(s); }, 6s))
      << estimator->log();
  // The 8 silent subjects' bridging states (estimator.bridge_max_s = 1 s) are over by now.
  std::this_thread::sleep_for(1500ms);
  const std::size_t before = observer.states("light01").size();
  std::this_thread::sleep_for(1s);
  const std::size_t after = observer.states("light01").size();
  EXPECT_GE(after - before, 80u) << "the remaining subject at its full 100 Hz again";
  EXPECT_EQ(light->wait(15s), std::optional<int>(0)) << light->log();
  prediction->signal(SIGTERM);
  estimator->signal(SIGTERM);
  EXPECT_EQ(estimator->wait(10s), std::optional<int>(0)) << estimator->log();
  EXPECT_EQ(prediction->wait(10s), std::optional<int>(0)) << prediction->log();
}

}  // namespace
}  // namespace gaitcast::system_test
