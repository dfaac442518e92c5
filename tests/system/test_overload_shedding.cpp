// G31 (docs/method.md): the estimator service sheds an overload fairly. In-process and
// single-threaded, no DDS entities, no clocks: the test plays the worker pool itself (the same
// ReadyRing, one drain() per turn, requeued when drain() says more waits) and offers every
// subject one sample per 10 ms tick while only `turns` drains fit into a tick.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimator/ready_ring.hpp"
#include "estimator/step_budget.hpp"
#include "estimator/subject_slot.hpp"
#include "model_fixture.hpp"

namespace gaitcast::estimator {
namespace {

constexpr std::int64_t kPeriodNs = 10'000'000;  // 100 Hz in, 100 Hz estimator
constexpr double kTwoPi = 6.283185307179586;

struct Published {
  std::uint64_t joint_seq;
  int tick;
};

class Shedding : public ::testing::Test {
 protected:
  Shedding() : model_(std::make_shared<GaitModel>(testing::make_random_model(4, 5))), predictor_(*model_) {
    shared_.model = model_;
    shared_.model_id = "test";
    shared_.predictor = &predictor_;
    shared_.period_ns = kPeriodNs;
    shared_.bridge_max_ns = 0;  // no bridging: every publish is a step
    shared_.inbox_depth = 16;
    shared_.publish = [this](const msg::GaitState& s) {
      published_[s.subject_id().to_string()].push_back({s.joint_seq(), tick_});
      // A source so fast (or a step so slow) that its next sample is in while it is stepped.
      if (hog_ && s.subject_id().to_string() == hog_->id() && hog_posts_ > 0) {
        --hog_posts_;
        post(*hog_, s.joint_seq() + 1);
      }
      return true;
    };
    js_.velocity_valid({true, true, true, true, true, true});
    js_.angle_valid({true, true, true, true, true, true});
  }

  std::shared_ptr<SubjectSlot> add_subject(const std::string& id) {
    slots_.push_back(std::make_shared<SubjectSlot>(id, shared_));
    return slots_.back();
  }
  /// Sample `seq` of subject `id`: a walk-like sinusoid at the 10 ms grid.
  bool post(SubjectSlot& slot, std::uint64_t seq) {
    const double t = static_cast<double>(seq) * 0.01;
    js_.subject_id(slot.id());
    js_.seq(seq);
    js_.stamp_ns(static_cast<std::int64_t>(seq) * kPeriodNs);
    for (std::size_t c = 0; c < 6; ++c) {
      js_.angle_rad()[c] = 0.3 * std::sin(kTwoPi * (t + 0.1 * static_cast<double>(c)));
      js_.velocity_rad_s()[c] = 1.9 * std::cos(kTwoPi * (t + 0.1 * static_cast<double>(c)));
    }
    return slot.post(js_, static_cast<std::int64_t>(seq) * kPeriodNs);
  }
  /// One tick: every subject offers sample `seq`, then at most `turns` drains.
  void tick(std::uint64_t seq, int turns) {
    for (auto& slot : slots_) {
      if (post(*slot, seq)) ring_.push(slot);
    }
    for (int i = 0; i < turns; ++i) {
      auto slot = ring_.pop();
      if (!slot) break;
      if (slot->drain(ring_.size() > 0)) ring_.push(std::move(slot));
    }
    ++tick_;
  }

  std::shared_ptr<GaitModel> model_;
  Predictor predictor_;
  SharedContext shared_;
  msg::JointState js_;
  std::vector<std::shared_ptr<SubjectSlot>> slots_;
  ReadyRing ring_{64};
  std::map<std::string, std::vector<Published>> published_;
  int tick_ = 0;
  std::shared_ptr<SubjectSlot> hog_;
  int hog_posts_ = 0;
};

TEST_F(Shedding, ABacklogIsOneStepOnTheNewestSampleAndTheRestCountedShed) {
  auto slot = add_subject("s01");
  EXPECT_TRUE(post(*slot, 1));  // idle slot: schedule it
  for (std::uint64_t seq = 2; seq <= 5; ++seq) EXPECT_FALSE(post(*slot, seq));
  EXPECT_FALSE(slot->drain(true));  // other subjects waiting: nothing left after the step
  ASSERT_EQ(published_["s01"].size(), 1u);
  EXPECT_EQ(published_["s01"][0].joint_seq, 5u);
  EXPECT_EQ(shared_.shed.load(), 4u);
  EXPECT_EQ(shared_.dropped.load(), 4u);
  EXPECT_EQ(shared_.steps.load(), 1u);
  // The shed samples were seen: no gap in the subject's sequence.
  EXPECT_EQ(shared_.gaps.load(), 0u);
  EXPECT_EQ(shared_.missing.load(), 0u);
  // A sample beyond the inbox (16) evicts the oldest: also shed, still one step.
  EXPECT_TRUE(post(*slot, 6));
  for (std::uint64_t seq = 7; seq <= 25; ++seq) EXPECT_FALSE(post(*slot, seq));
  EXPECT_FALSE(slot->drain(true));
  ASSERT_EQ(published_["s01"].size(), 2u);
  EXPECT_EQ(published_["s01"][1].joint_seq, 25u);
  EXPECT_EQ(shared_.shed.load(), 4u + 19u);
  EXPECT_EQ(shared_.steps.load(), 2u);
  EXPECT_EQ(shared_.gaps.load(), 1u);  // the 4 evicted samples (6-9) never reached the estimator
  EXPECT_EQ(shared_.missing.load(), 4u);
}

TEST_F(Shedding, ALateBurstOfOneSubjectAloneIsSteppedInOrder) {
  // Nobody else waits for a worker: stepping the backlog delays no one, and every sample
  // enters the MHE window (SensorFaults.DelayedSamplesAreBridgedThenUsed end to end).
  auto slot = add_subject("s01");
  EXPECT_TRUE(post(*slot, 1));
  for (std::uint64_t seq = 2; seq <= 5; ++seq) EXPECT_FALSE(post(*slot, seq));
  EXPECT_FALSE(slot->drain(false));  // all in one turn
  ASSERT_EQ(published_["s01"].size(), 5u);
  for (std::uint64_t i = 0; i < 5; ++i) EXPECT_EQ(published_["s01"][i].joint_seq, i + 1);
  EXPECT_EQ(shared_.shed.load(), 0u);
}

TEST_F(Shedding, WithinCapacityEverySampleIsStepped) {
  for (int s = 0; s < 8; ++s) add_subject("s" + std::to_string(s));
  for (std::uint64_t seq = 1; seq <= 100; ++seq) tick(seq, 8);
  EXPECT_EQ(shared_.shed.load(), 0u);
  EXPECT_EQ(shared_.steps.load(), 800u);
  for (const auto& [id, p] : published_) EXPECT_EQ(p.size(), 100u) << id;
}

TEST_F(Shedding, ASubjectWithASampleInAfterEachStepYieldsToTheOthers) {
  hog_ = add_subject("hog");
  for (int s = 1; s < 4; ++s) add_subject("s" + std::to_string(s));
  hog_posts_ = 1000;
  // One tick's worth of turns per tick, each subject's sample posted first: the hog's next
  // sample is always waiting, but it gets one step per turn and goes behind the others.
  for (std::uint64_t seq = 1; seq <= 5; ++seq) tick(seq * 1000, 4);
  ASSERT_EQ(published_.size(), 4u);
  for (const auto& [id, p] : published_) EXPECT_EQ(p.size(), 5u) << id;
}

TEST_F(Shedding, OverloadDecimatesEverySubjectEvenlyWithFreshSamplesAndRecovers) {
  constexpr int kSubjects = 12, kTurns = 4, kTicks = 300;  // a third of the load fits
  for (int s = 0; s < kSubjects; ++s) add_subject("s" + std::to_string(s));
  std::uint64_t seq = 0;
  for (int t = 0; t < kTicks; ++t) tick(++seq, kTurns);
  // Work-conserving: every turn was a step.
  EXPECT_EQ(shared_.steps.load(), static_cast<std::uint64_t>(kTurns * kTicks));
  std::size_t fewest = SIZE_MAX, most = 0;
  for (const auto& [id, p] : published_) {
    fewest = std::min(fewest, p.size());
    most = std::max(most, p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      // The step is on the newest sample offered (seq = tick + 1): latency does not grow.
      EXPECT_EQ(p[i].joint_seq, static_cast<std::uint64_t>(p[i].tick) + 1) << id << " step " << i;
      // Evenly spaced: every kSubjects / kTurns = 3 ticks, never starved longer.
      if (i > 0) {
        EXPECT_LE(p[i].tick - p[i - 1].tick, 3) << id << " step " << i;
      }
    }
  }
  ASSERT_EQ(published_.size(), static_cast<std::size_t>(kSubjects));  // nobody starved
  EXPECT_LE(most - fewest, 1u);
  EXPECT_GE(fewest, static_cast<std::size_t>(kTurns * kTicks / kSubjects - 1));
  // Bounded: what was offered is stepped, shed, or among the few samples still queued.
  const std::uint64_t offered = static_cast<std::uint64_t>(kSubjects) * kTicks;
  const std::uint64_t accounted = shared_.steps.load() + shared_.shed.load();
  EXPECT_LE(accounted, offered);
  EXPECT_LE(offered - accounted, static_cast<std::uint64_t>(kSubjects * 3));
  EXPECT_EQ(shared_.gaps.load(), 0u);  // no inbox overflow: nothing lost unseen

  // The load drops (enough turns for everyone): full rate again within one round.
  for (int t = 0; t < 3; ++t) tick(++seq, kSubjects * 2);
  const std::uint64_t shed_after = shared_.shed.load(), steps_after = shared_.steps.load();
  for (int t = 0; t < 50; ++t) tick(++seq, kSubjects * 2);
  EXPECT_EQ(shared_.shed.load(), shed_after);
  EXPECT_EQ(shared_.steps.load() - steps_after, static_cast<std::uint64_t>(kSubjects * 50));
}

TEST(StepBudget, PacesStepsToTheBudgetAfterABurstAndIsFreeWhenUnlimited) {
  StepBudget unlimited(0.0);
  EXPECT_TRUE(unlimited.unlimited());
  EXPECT_EQ(unlimited.book(123), 123);
  StepBudget budget(1000.0, 0.01);  // 1 ms apart, a 10 ms burst
  const std::int64_t t0 = 5'000'000'000;
  // Two workers asking as fast as they can for 1 s: each starts at its booked instant.
  std::int64_t now = t0;
  int started = 0, immediate = 0;
  while (now < t0 + 1'000'000'000) {
    const std::int64_t start = budget.book(now);
    if (start <= now) ++immediate;
    now = std::max(now, start);
    ++started;
  }
  EXPECT_EQ(immediate, 11);  // the burst: 10 ms of budget at once, then paced
  EXPECT_LE(started, 1000 + 11);
  EXPECT_GE(started, 1000);
  // After a quiet spell the burst is available again, not the whole spell's budget.
  now += 5'000'000'000;
  immediate = 0;
  for (int i = 0; i < 100; ++i) immediate += budget.book(now) <= now ? 1 : 0;
  EXPECT_EQ(immediate, 11);
}

}  // namespace
}  // namespace gaitcast::estimator
