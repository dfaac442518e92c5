// Sharding by subject: two estimator processes split three subjects by content filter (a list
// of ids and a LIKE pattern); every subject is estimated by exactly one shard, and a shard
// processes only its own subjects' samples (the id filter drops the others on receipt,
// common/dds/id_filter.hpp).
#include <gtest/gtest.h>

#include <set>
#include <thread>

#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

TEST(Shards, TwoEstimatorsSplitTheSubjectsAndEachSubjectHasOneEstimator) {
  const int domain = 202;
  Launcher launch(domain, "shards");
  Observer observer(domain);
  auto prediction = launch.prediction();
  auto shard_a = launch.estimator({"--instance", "shardA", "--shard", "synth01", "synth02"}, "estimatorA");
  auto shard_b = launch.estimator({"--instance", "shardB", "--set", "shard.pattern=%03"}, "estimatorB");
  ASSERT_TRUE(observer.wait_status("estimator", "shardA", [](const auto&) { return true; }, 10s)) << shard_a->log();
  ASSERT_TRUE(observer.wait_status("estimator", "shardB", [](const auto&) { return true; }, 10s)) << shard_b->log();
  ASSERT_TRUE(observer.wait_for_events_writer(10s));
  auto bridge = launch.bridge({"--synthetic", "3", "--duration", "4", "--set", "bridge.wait_for_readers=2"});
  EXPECT_EQ(bridge->wait(20s), std::optional<int>(0)) << bridge->log();
  // Each shard's status has counted at least the samples behind every state seen of its
  // subjects (one state per sample taken): the final counts, without waiting a status period.
  auto estimated = [&](std::initializer_list<const char*> ids) {
    std::uint64_t n = 0;
    for (const char* id : ids)
      for (const auto& s : observer.states(id)) n += s.bridging_gap() ? 0 : 1;
    return n;
  };
  ASSERT_TRUE(wait_until([&] {
    auto a = observer.status("estimator", "shardA");
    auto b = observer.status("estimator", "shardB");
    return a && b && a->received() >= estimated({"synth01", "synth02"}) && b->received() >= estimated({"synth03"});
  }, 5s));

  for (const char* id : {"synth01", "synth02", "synth03"}) {
    const auto states = observer.states(id);
    EXPECT_GT(states.size(), 250u) << id;
    std::set<std::uint64_t> seqs;
    for (const auto& s : states) {
      EXPECT_TRUE(seqs.insert(s.seq()).second) << id << ": seq " << s.seq() << " twice: two shards estimate it";
    }
    int locked_events = 0;
    for (const auto& e : observer.events(id)) locked_events += e.locked() ? 1 : 0;
    EXPECT_GT(locked_events, 150) << id;
  }
  auto a = observer.status("estimator", "shardA");
  auto b = observer.status("estimator", "shardB");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->subjects(), 2u);
  EXPECT_EQ(b->subjects(), 1u);
  // Content filtering: each shard got only its subjects' samples (1/3 and 2/3 of them).
  const double total = static_cast<double>(a->received() + b->received());
  EXPECT_NEAR(static_cast<double>(b->received()) / total, 1.0 / 3.0, 0.05);
  EXPECT_NEAR(static_cast<double>(a->received()) / total, 2.0 / 3.0, 0.05);
  for (auto* p : {&shard_a, &shard_b, &prediction}) {
    (*p)->signal(SIGTERM);
    EXPECT_EQ((*p)->wait(10s), std::optional<int>(0)) << (*p)->log();
  }
}

}  // namespace
}  // namespace gaitcast::system_test
