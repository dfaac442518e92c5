// Security checks (issue 7, item 6; docs/reliability.md "Security checks"): the real services
// refuse a model file or a config file that someone else could have written, before they
// use it, with exit code 2 and a message naming the file and the reason:
// - world-writable (mode o+w), whoever runs the service;
// - when running as root: owned by anyone but root or the service user ("gaitcast").
// The same bytes with safe permissions are accepted, so the refusal is the permission's.
// The rules themselves are unit-tested in tests/security/test_file_security.cpp.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

struct Outcome {
  int code;
  std::string output;
};

class FileTrust : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = make_temp_dir("file-trust"); }  // mode 0700: a safe folder
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// A copy of `source` (or `text`) with the given mode and owner.
  std::string copy_model(const std::string& name, mode_t mode, uid_t owner = 0) {
    const std::string p = dir_ + "/" + name;
    std::filesystem::copy_file(model_path(), p, std::filesystem::copy_options::overwrite_existing);
    EXPECT_EQ(chmod(p.c_str(), mode), 0);  // explicit: the umask must not decide
    if (geteuid() == 0) {
      EXPECT_EQ(chown(p.c_str(), owner, owner), 0);
    }
    return p;
  }
  std::string write(const std::string& name, const std::string& text, mode_t mode, uid_t owner = 0) {
    const std::string p = dir_ + "/" + name;
    std::ofstream(p) << text;
    EXPECT_EQ(chmod(p.c_str(), mode), 0);
    if (geteuid() == 0) {
      EXPECT_EQ(chown(p.c_str(), owner, owner), 0);
    }
    return p;
  }
  Outcome run(const std::string& program, const std::vector<std::string>& args) {
    const std::string log = dir_ + "/run-" + std::to_string(++runs_) + ".log";
    const int code = run_to_completion(program, args, log, 20s);
    return {code, read_file(log)};
  }
  /// Exit code 2, and the message names the file and the reason.
  void expect_refused(const std::string& program, const std::vector<std::string>& args, const std::string& file,
                      const std::string& reason) {
    const Outcome o = run(program, args);
    EXPECT_EQ(o.code, 2) << program << ":\n" << o.output;
    EXPECT_NE(o.output.find(file), std::string::npos) << "the message should name " << file << ":\n" << o.output;
    EXPECT_NE(o.output.find(reason), std::string::npos) << "the message should say " << reason << ":\n" << o.output;
    EXPECT_NE(o.output.find("refused"), std::string::npos) << o.output;
  }
  std::vector<std::string> domain_args() const { return {"--set", "dds.domain_id=230"}; }

  std::string dir_;
  int runs_ = 0;
};

TEST_F(FileTrust, AWorldWritableModelIsRefusedByBothServicesThatLoadOne) {
  const std::string bad = copy_model("ww-model.json", 0666);
  for (const char* program : {"gaitcast-estimator", "gaitcast-prediction"}) {
    auto args = domain_args();
    args.insert(args.end(), {"--model", bad});
    expect_refused(program, args, bad, "world-writable");
  }
  // The same bytes, not world-writable: the prediction service starts and stops cleanly.
  const std::string good = copy_model("model.json", 0644);
  auto args = domain_args();
  args.insert(args.end(), {"--model", good});
  Observer observer(230);  // domain_args()' domain
  Process p("gaitcast-prediction", args, dir_ + "/good.log");
  // Started: it serves horizon requests (a refused model would have made it exit instead).
  ASSERT_TRUE(observer.wait_for_prediction_service(10s)) << p.log();
  ASSERT_TRUE(p.running()) << p.log();
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait(10s), std::optional<int>(0)) << p.log();
}

TEST_F(FileTrust, AsRootAModelOwnedBySomeoneElseIsRefused) {
  if (geteuid() != 0) GTEST_SKIP() << "the ownership rule applies to a service running as root";
  const std::string theirs = copy_model("nobody-model.json", 0644, 65534);  // nobody
  for (const char* program : {"gaitcast-estimator", "gaitcast-prediction"}) {
    auto args = domain_args();
    args.insert(args.end(), {"--model", theirs});
    expect_refused(program, args, theirs, "untrusted_owner");
  }
  // A symlink owned by root to that file is no way around it: the target is checked.
  const std::string link = dir_ + "/link-model.json";
  std::filesystem::create_symlink(theirs, link);
  auto args = domain_args();
  args.insert(args.end(), {"--model", link});
  expect_refused("gaitcast-estimator", args, link, "owned by uid 65534");
}

TEST_F(FileTrust, AConfigFileOthersCouldWriteIsRefusedByEveryService) {
  const std::string text = R"({"log": {"level": "info"}})";
  const std::string ww = write("ww.json", text, 0666);
  for (const char* program : {"gaitcast-estimator", "gaitcast-prediction", "gaitcast-encoder-bridge"}) {
    expect_refused(program, {"--config", ww, "--print-config"}, ww, "world-writable");
  }
  if (geteuid() == 0) {
    const std::string theirs = write("nobody.json", text, 0644, 65534);
    expect_refused("gaitcast-encoder-bridge", {"--config", theirs, "--print-config"}, theirs, "untrusted_owner");
  }
  // The same text, safe: accepted (and applied: --print-config shows it).
  const std::string good = write("good.json", R"({"log": {"level": "warn"}})", 0644);
  const Outcome o = run("gaitcast-encoder-bridge", {"--config", good, "--print-config"});
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("\"log.level\":\"warn\""), std::string::npos) << o.output;
}

}  // namespace
}  // namespace gaitcast::system_test
