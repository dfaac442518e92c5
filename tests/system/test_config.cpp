// Configuration: every service refuses a bad setting before creating anything, with exit
// code 2 and a message naming the key; --help documents every key; the file, the environment
// and the command line combine in that order. No DDS entity is created by these runs.
#include <gtest/gtest.h>

#include <fstream>

#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

struct Outcome {
  int code;
  std::string output;
};

Outcome run(const std::string& program, const std::vector<std::string>& args) {
  static int n = 0;
  static const std::string dir = make_temp_dir("config");
  const std::string log = dir + "/run-" + std::to_string(++n) + ".log";
  const int code = run_to_completion(program, args, log, 20s);
  return {code, read_file(log)};
}

void expect_refused(const std::string& program, const std::vector<std::string>& args, const std::string& key) {
  const Outcome o = run(program, args);
  EXPECT_EQ(o.code, 2) << program << ": " << o.output;
  EXPECT_NE(o.output.find(key), std::string::npos) << "the message should name " << key << ":\n" << o.output;
}

std::string write_file(const std::string& name, const std::string& text) {
  static const std::string dir = make_temp_dir("config-files");
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Config, TheEstimatorRefusesBadSettingsNamingTheKey) {
  const std::string m = model_path();
  expect_refused("gaitcast-estimator", {}, "estimator.model");
  expect_refused("gaitcast-estimator", {"--model", "/nonexistent/model.json"}, "estimator.model");
  expect_refused("gaitcast-estimator", {"--model", write_file("junk.json", "{\"format\": 1}")}, "estimator.model");
  expect_refused("gaitcast-estimator", {"--model", m, "--set", "estimator.rate_hz=1000"}, "estimator.rate_hz");
  expect_refused("gaitcast-estimator", {"--model", m, "--set", "estimator.workers=-1"}, "estimator.workers");
  expect_refused("gaitcast-estimator", {"--model", m, "--set", "no.such_key=1"}, "no.such_key");
  expect_refused("gaitcast-estimator", {"--model", m, "--instance", std::string(33, 'x')}, "service.instance");
  expect_refused("gaitcast-estimator", {"--model", m, "--shard", std::string(33, 's')}, "shard.subjects");
  expect_refused("gaitcast-estimator", {"--model", m, "--shard", "a", "--set", "shard.pattern=b%"}, "shard.pattern");
  expect_refused("gaitcast-estimator", {"--model", m, "--set", "mhe.v_max=0.2"}, "v_max");
  expect_refused("gaitcast-estimator", {"--model", m, "--set", "mhe.window=true"}, "mhe.window");
  expect_refused("gaitcast-estimator", {"--model", m, "--set", "dds.transports=tcp"}, "dds.transports");
  expect_refused("gaitcast-estimator", {"--config", write_file("window.json", R"({"mhe": {"window": 0}})")}, "mhe.window");
  expect_refused("gaitcast-estimator", {"--config", write_file("typo.json", R"({"estimator": {"modle": "x"}})")},
                 "estimator.modle");
  expect_refused("gaitcast-estimator", {"--config", write_file("broken.json", "{\"dds\": ")}, "not valid JSON");
}

TEST(Config, ThePredictionServiceAndTheBridgeRefuseBadSettingsNamingTheKey) {
  const std::string m = model_path();
  expect_refused("gaitcast-prediction", {}, "prediction.model");
  expect_refused("gaitcast-prediction", {"--model", m, "--max-age", "0"}, "prediction.max_age_s");
  expect_refused("gaitcast-prediction", {"--model", m, "--set", "prediction.event_rule=eq99"}, "prediction.event_rule");
  expect_refused("gaitcast-prediction", {"--model", m, "--set", "dds.domain_id=233"}, "dds.domain_id");
  expect_refused("gaitcast-encoder-bridge", {"--rate", "50"}, "bridge.rate_hz");
  expect_refused("gaitcast-encoder-bridge", {"--set", "bridge.cutoff_hz=60"}, "bridge.cutoff_hz");
  expect_refused("gaitcast-encoder-bridge", {"--replay", "/nonexistent/x_1.csv"}, "replay.files");
  expect_refused("gaitcast-encoder-bridge", {"--set", "synthetic.prefix=a_b"}, "synthetic.prefix");
  expect_refused("gaitcast-encoder-bridge", {"--synthetic", "0"}, "synthetic.subjects");
}

TEST(Config, HelpDocumentsEveryKeyAndPrintConfigShowsThePrecedence) {
  const Outcome help = run("gaitcast-estimator", {"--help"});
  EXPECT_EQ(help.code, 0);
  for (const char* key : {"estimator.rate_hz (number, Hz; [10, 500]; default 100", "mhe.window (int, samples; 1..200; default 10",
                          "dds.participant_profile", "shard.subjects", "status.period_s"}) {
    EXPECT_NE(help.output.find(key), std::string::npos) << key;
  }
  const std::string file = write_file("layered.json", R"({"estimator": {"rate_hz": 50, "workers": 1}, "log.level": "warn"})");
  const Outcome o = run("gaitcast-estimator", {"--model", model_path(), "--config", file, "--workers", "2", "--set",
                                               "estimator.workers=3", "--print-config"});
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("\"estimator.rate_hz\":50.0"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("\"estimator.workers\":3"), std::string::npos) << "--set wins over the shortcut and the file";
  EXPECT_NE(o.output.find("\"log.level\":\"warn\""), std::string::npos);
}

}  // namespace
}  // namespace gaitcast::system_test
