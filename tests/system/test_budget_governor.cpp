// G31a (docs/method.md): the estimator's step budget follows the host's idle CPU. The governor's
// decisions, the /proc/stat signal and the budget's re-pacing, without DDS or real load.
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "estimator/budget_governor.hpp"
#include "estimator/step_budget.hpp"
#include "runtime/host_cpu.hpp"

namespace gaitcast::estimator {
namespace {

TEST(BudgetGovernor, CutsOnASaturatedHostNeverBelowTheFloorAndLiftsOnceTheLoadFits) {
  BudgetGovernor off(BudgetGovernorConfig{});
  EXPECT_FALSE(off.enabled());
  EXPECT_EQ(off.update(0.0, 20000, 0, 200), 0.0);

  BudgetGovernor g(BudgetGovernorConfig{25.0, 0.10});
  // 200 subjects at 100 Hz offered, 8 000 steps/s done, the host saturated: cut below what is done.
  EXPECT_DOUBLE_EQ(g.update(0.01, 8000, 12000, 200), 0.85 * 8000);
  double last = g.budget();
  for (int i = 0; i < 40; ++i) {
    const double b = g.update(0.02, last, 20000 - last, 200);
    EXPECT_LE(b, last);
    EXPECT_GE(b, 25.0 * 200) << "every subject keeps 25 Hz";
    last = b;
  }
  EXPECT_DOUBLE_EQ(last, 5000.0);
  // Idle between the target and twice it: held.
  EXPECT_DOUBLE_EQ(g.update(0.15, 5000, 15000, 200), 5000.0);
  // Twice the target idle: raised step by step, lifted once it covers what is offered.
  int periods = 0;
  while (g.update(0.30, g.budget(), 20000 - g.budget(), 200) > 0.0) {
    ASSERT_LT(++periods, 20);
  }
  EXPECT_GE(periods, 3);
  EXPECT_EQ(g.budget(), 0.0);
}

TEST(BudgetGovernor, ALoadDropLiftsTheBudgetAtOnceAndAFullHostAtTheFloorIsNotCut) {
  BudgetGovernor g(BudgetGovernorConfig{25.0, 0.10});
  ASSERT_GT(g.update(0.0, 10000, 5000, 150), 0.0);
  // 100 of 150 subjects leave: 5 000 offered, under the budget of 8 500, nothing shed.
  EXPECT_EQ(g.update(0.12, 5000, 0, 50), 0.0);
  // Another tenant saturates the host while this service steps no more than the floor: no cut.
  EXPECT_EQ(g.update(0.0, 25.0 * 40, 0, 40), 0.0);
}

TEST(StepBudget, ANewRatePacesTheNextBookingsAndZeroLiftsIt) {
  StepBudget budget(1000.0, 0.0);
  const std::int64_t t0 = 1'000'000'000;
  EXPECT_EQ(budget.book(t0), t0);
  EXPECT_EQ(budget.book(t0), t0 + 1'000'000);
  budget.set_rate(100.0);  // 10 ms apart from the next booking after the one already made
  EXPECT_EQ(budget.book(t0), t0 + 2'000'000);
  EXPECT_EQ(budget.book(t0), t0 + 12'000'000);
  budget.set_rate(0.0);
  EXPECT_TRUE(budget.unlimited());
  EXPECT_EQ(budget.book(t0), t0);
}

}  // namespace
}  // namespace gaitcast::estimator

namespace gaitcast::runtime {
namespace {

TEST(HostCpu, ParsesTheAggregateLineAndRefusesAnyOther) {
  const auto t = parse_proc_stat_cpu("cpu  100 0 50 800 50 0 0 0 0 0");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->idle, 850u);
  EXPECT_EQ(t->total, 1000u);
  EXPECT_FALSE(parse_proc_stat_cpu("cpu0 100 0 50 800 50 0 0 0"));
  EXPECT_FALSE(parse_proc_stat_cpu("cpu  1 2 x 4"));
  EXPECT_FALSE(parse_proc_stat_cpu("cpu  1 2 3"));
  EXPECT_FALSE(parse_proc_stat_cpu("cpu  -1 2 3 4"));
  EXPECT_FALSE(parse_proc_stat_cpu("cpu  18446744073709551615 1 1 1"));
  EXPECT_FALSE(parse_proc_stat_cpu(""));
}

TEST(HostCpu, IdleShareBetweenSamplesAndNothingFromAMissingOrBrokenFile) {
  const std::string path = ::testing::TempDir() + "/gaitcast_proc_stat";
  std::ofstream(path) << "cpu  100 0 50 800 50 0 0 0 0 0\ncpu0 1 2 3 4\n";
  HostCpuIdle idle(path);
  EXPECT_FALSE(idle.sample()) << "no period yet";
  std::ofstream(path) << "cpu  170 0 50 820 60 0 0 0 0 0\n";  // +100 jiffies, of which 30 idle
  const auto share = idle.sample();
  ASSERT_TRUE(share);
  EXPECT_DOUBLE_EQ(*share, 0.3);
  std::ofstream(path) << "garbage\n";
  EXPECT_FALSE(idle.sample());
  std::remove(path.c_str());
  EXPECT_FALSE(idle.sample());
}

}  // namespace
}  // namespace gaitcast::runtime
