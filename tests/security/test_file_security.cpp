// runtime::check_trusted_file / read_trusted_file: model and config files others could have
// written are refused, naming the file and the reason (issue 7, item 6).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <optional>
#include <string>

#include "runtime/file_security.hpp"

namespace gaitcast::runtime {
namespace {

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/gaitcast-filesec-XXXXXX";
    const char* d = mkdtemp(tmpl);
    if (d == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = d;
  }
  ~TempDir() { std::system(("rm -rf '" + path_ + "'").c_str()); }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  std::string write(const std::string& name, const std::string& text, mode_t mode = 0644) const {
    const std::string p = file(name);
    std::ofstream(p) << text;
    chmod(p.c_str(), mode);  // explicit: the umask must not decide what is tested
    return p;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

FileTrust not_root() { return FileTrust{false, std::nullopt, ""}; }
FileTrust as_root(uid_t service_uid) { return FileTrust{true, service_uid, "gaitcast"}; }

std::optional<FileSecurityError> refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const FileSecurityError& e) {
    return e;
  }
  return std::nullopt;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(FileSecurity, AcceptsAPrivateRegularFileAndReadsItExactly) {
  TempDir d;
  const std::string p = d.write("model.json", "{\"format\": 1}\n", 0644);
  EXPECT_NO_THROW(check_trusted_file(p, "model file", not_root()));
  EXPECT_EQ(read_trusted_file(p, "model file", not_root()), "{\"format\": 1}\n");
  chmod(p.c_str(), 0600);
  EXPECT_EQ(read_trusted_file(p, "model file", not_root()), "{\"format\": 1}\n");
}

TEST(FileSecurity, RefusesAWorldWritableFileNamingItAndTheFix) {
  TempDir d;
  const std::string p = d.write("model.json", "{}", 0666);
  for (auto check : {std::function<void()>([&] { check_trusted_file(p, "model file", not_root()); }),
                     std::function<void()>([&] { read_trusted_file(p, "model file", not_root()); })}) {
    const auto e = refusal(check);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->reason(), "world_writable");
    EXPECT_EQ(e->path(), p);
    EXPECT_EQ(std::string(e->what()), "model file '" + p + "' refused: it is world-writable (mode 0666), anyone could "
                                      "have changed it; fix: chmod o-w '" + p + "'");
  }
  chmod(p.c_str(), 0646);  // only "others" may write: still refused
  EXPECT_EQ(refusal([&] { check_trusted_file(p, "config file", not_root()); })->reason(), "world_writable");
  chmod(p.c_str(), 0664);  // group-writable is the operator's business
  EXPECT_NO_THROW(check_trusted_file(p, "config file", not_root()));
}

TEST(FileSecurity, RefusesMissingFilesAndNonRegularFiles) {
  TempDir d;
  auto e = refusal([&] { check_trusted_file(d.file("nope.json"), "config file", not_root()); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->reason(), "not_found");
  EXPECT_EQ(std::string(e->what()), "config file '" + d.file("nope.json") + "' refused: it does not exist");

  e = refusal([&] { read_trusted_file(d.path(), "config file", not_root()); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->reason(), "not_regular");

  // A FIFO is refused at once (opened non-blocking), not waited on.
  const std::string fifo = d.file("fifo");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  e = refusal([&] { read_trusted_file(fifo, "config file", not_root()); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->reason(), "not_regular");
}

TEST(FileSecurity, ChecksTheTargetOfASymlinkAndNamesBoth) {
  TempDir d;
  const std::string target = d.write("real.json", "{}", 0666);
  const std::string link = d.file("model.json");
  ASSERT_EQ(symlink(target.c_str(), link.c_str()), 0);
  const auto e = refusal([&] { read_trusted_file(link, "model file", not_root()); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->reason(), "world_writable");
  EXPECT_TRUE(contains(e->what(), "model file '" + link + "' (a symlink to '")) << e->what();
  EXPECT_TRUE(contains(e->what(), "real.json') refused: it is world-writable")) << e->what();

  chmod(target.c_str(), 0644);
  EXPECT_EQ(read_trusted_file(link, "model file", not_root()), "{}");

  const std::string dangling = d.file("dangling.json");
  ASSERT_EQ(symlink(d.file("gone.json").c_str(), dangling.c_str()), 0);
  EXPECT_EQ(refusal([&] { check_trusted_file(dangling, "model file", not_root()); })->reason(), "not_found");
}

TEST(FileSecurity, RefusesAFileInAWorldWritableFolderUnlessItIsSticky) {
  TempDir d;
  const std::string dir = d.file("shared");
  ASSERT_EQ(mkdir(dir.c_str(), 0755), 0);
  const std::string p = dir + "/model.json";
  std::ofstream(p) << "{}";
  chmod(p.c_str(), 0644);
  chmod(dir.c_str(), 0777);
  const auto e = refusal([&] { check_trusted_file(p, "model file", not_root()); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->reason(), "unsafe_folder");
  EXPECT_TRUE(contains(e->what(), "its folder '" + dir + "' is world-writable (mode 0777) without the sticky bit"))
      << e->what();
  chmod(dir.c_str(), 01777);  // like /tmp: only the owner may replace the file
  EXPECT_NO_THROW(check_trusted_file(p, "model file", not_root()));

  // A safe link into an unsafe folder is refused too: the target can be replaced.
  chmod(dir.c_str(), 0777);
  const std::string link = d.file("model-link.json");
  ASSERT_EQ(symlink(p.c_str(), link.c_str()), 0);
  EXPECT_EQ(refusal([&] { read_trusted_file(link, "model file", not_root()); })->reason(), "unsafe_folder");
}

TEST(FileSecurity, AsRootOnlyFilesOfRootOrTheServiceUserAreTrusted) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to give files to other users (chown)";
  TempDir d;
  constexpr uid_t kService = 64123, kStranger = 64124;
  const std::string p = d.write("model.json", "{}", 0644);

  EXPECT_NO_THROW(check_trusted_file(p, "model file", as_root(kService)));  // owned by root
  ASSERT_EQ(chown(p.c_str(), kService, static_cast<gid_t>(-1)), 0);
  EXPECT_NO_THROW(check_trusted_file(p, "model file", as_root(kService)));
  EXPECT_EQ(read_trusted_file(p, "model file", as_root(kService)), "{}");

  ASSERT_EQ(chown(p.c_str(), kStranger, static_cast<gid_t>(-1)), 0);
  const auto e = refusal([&] { read_trusted_file(p, "model file", as_root(kService)); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->reason(), "untrusted_owner");
  EXPECT_TRUE(contains(e->what(), "model file '" + p + "' refused: it is owned by uid 64124")) << e->what();
  EXPECT_TRUE(contains(e->what(), "only files owned by root or gaitcast (uid 64123) are trusted")) << e->what();
  // Not running as root, ownership is not the question (the file is not writable by others).
  EXPECT_NO_THROW(check_trusted_file(p, "model file", not_root()));
  // Without a service account, only root's files pass.
  EXPECT_EQ(refusal([&] { check_trusted_file(p, "model file", FileTrust{true, std::nullopt, ""}); })->reason(),
            "untrusted_owner");
  // Through a symlink owned by root, the target's owner still decides.
  const std::string link = d.file("link.json");
  ASSERT_EQ(symlink(p.c_str(), link.c_str()), 0);
  EXPECT_EQ(refusal([&] { check_trusted_file(link, "model file", as_root(kService)); })->reason(), "untrusted_owner");
}

TEST(FileSecurity, ProcessTrustFollowsTheEffectiveUser) {
  const FileTrust t = file_trust_for_process("root");
  EXPECT_EQ(t.running_as_root, geteuid() == 0);
  ASSERT_TRUE(t.service_uid);
  EXPECT_EQ(*t.service_uid, 0u);
  EXPECT_FALSE(file_trust_for_process("no-such-user-gaitcast-test").service_uid);
}

}  // namespace
}  // namespace gaitcast::runtime
