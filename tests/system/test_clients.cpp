// The clients: `gaitcast query` prints a table of horizon predictions, and the example
// controller receives locked gait events and ok horizon replies; SIGINT stops the services
// cleanly (exit 0).
#include <gtest/gtest.h>

#include <thread>

#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

TEST(Clients, QueryPrintsATableAndTheExampleControllerGetsEventsAndHorizons) {
  const int domain = 203;
  Launcher launch(domain, "clients");
  Observer observer(domain);
  auto prediction = launch.prediction();
  auto estimator = launch.estimator();
  ASSERT_TRUE(observer.wait_for_state_writer(10s));
  auto bridge = launch.bridge({"--duration", "12", "--set", "bridge.wait_for_readers=1"});
  ASSERT_TRUE(wait_until([&] { auto r = observer.ask("synth01", {0.1}); return r && r->status() == msg::REPLY_OK; }, 10s));

  const std::string query_log = launch.dir() + "/query.log";
  EXPECT_EQ(run_to_completion("gaitcast", {"query", "--subject", "synth01", "--horizons", "0.05,0.1,0.5", "--domain",
                                           std::to_string(domain), "--wait-ok", "--timeout", "10"},
                              query_log, 20s),
            0);
  const std::string out = read_file(query_log);
  EXPECT_NE(out.find("subject synth01: ok"), std::string::npos) << out;
  EXPECT_NE(out.find("ankle_r"), std::string::npos) << out;
  EXPECT_NE(out.find("    0.500 hip_l"), std::string::npos) << out;

  const std::string controller_log = launch.dir() + "/controller.log";
  EXPECT_EQ(run_to_completion("gaitcast-controller-example",
                              {"--subject", "synth01", "--domain", std::to_string(domain), "--duration", "3",
                               "--query-period", "0.5"},
                              controller_log, 20s),
            0)
      << read_file(controller_log);
  EXPECT_NE(read_file(controller_log).find("horizon 0.100 s: knee_l"), std::string::npos);
  for (auto* p : {&bridge, &estimator, &prediction}) {
    (*p)->signal(SIGINT);
    EXPECT_EQ((*p)->wait(10s), std::optional<int>(0)) << (*p)->log();
  }
}

}  // namespace
}  // namespace gaitcast::system_test
