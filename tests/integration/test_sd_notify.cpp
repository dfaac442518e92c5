// notify_systemd (runtime/sd_notify.hpp): the datagram systemd's Type=notify waits for, sent to
// a socket this test binds in systemd's place (a path, or an abstract name with '@').
#include <gtest/gtest.h>

#include <poll.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstring>
#include <string>

#include "runtime/sd_notify.hpp"

namespace gaitcast::runtime {
namespace {

/// A datagram socket bound where NOTIFY_SOCKET points, as systemd's manager end.
class FakeManager {
 public:
  explicit FakeManager(const std::string& name) : name_(name) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::memcpy(addr.sun_path, name.data(), name.size());
    if (name[0] == '@') addr.sun_path[0] = '\0';
    if (name[0] == '/') ::unlink(name.c_str());
    bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&addr),
                    static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size())) == 0;
    ::setenv("NOTIFY_SOCKET", name.c_str(), 1);
  }
  ~FakeManager() {
    ::unsetenv("NOTIFY_SOCKET");
    ::close(fd_);
    if (name_[0] == '/') ::unlink(name_.c_str());
  }
  bool bound() const { return bound_; }
  /// The next datagram, waiting at most 2 s; empty on timeout.
  std::string receive() {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 2000) != 1) return {};
    char buf[256];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }

 private:
  std::string name_;
  int fd_ = -1;
  bool bound_ = false;
};

TEST(NotifySystemd, SendsTheStateToAPathSocket) {
  FakeManager m(::testing::TempDir() + "gaitcast_notify_" + std::to_string(::getpid()));
  ASSERT_TRUE(m.bound());
  EXPECT_EQ(notify_systemd("READY=1"), NotifyResult::kSent);
  EXPECT_EQ(m.receive(), "READY=1");
}

TEST(NotifySystemd, SendsToAnAbstractSocket) {
  FakeManager m("@gaitcast_notify_test_" + std::to_string(::getpid()));
  ASSERT_TRUE(m.bound());
  EXPECT_EQ(notify_systemd("STOPPING=1"), NotifyResult::kSent);
  EXPECT_EQ(m.receive(), "STOPPING=1");
}

TEST(NotifySystemd, DoesNothingOutsideSystemd) {
  ::unsetenv("NOTIFY_SOCKET");
  EXPECT_EQ(notify_systemd("READY=1"), NotifyResult::kNotConfigured);
}

TEST(NotifySystemd, ABadSocketIsAnErrorNotACrash) {
  std::string error;
  ::setenv("NOTIFY_SOCKET", "relative/path", 1);
  EXPECT_EQ(notify_systemd("READY=1", &error), NotifyResult::kFailed);
  EXPECT_NE(error.find("relative/path"), std::string::npos) << error;
  ::setenv("NOTIFY_SOCKET", "/nonexistent-dir/notify.sock", 1);
  EXPECT_EQ(notify_systemd("READY=1", &error), NotifyResult::kFailed);
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;
  ::setenv("NOTIFY_SOCKET", ("/" + std::string(200, 'x')).c_str(), 1);
  EXPECT_EQ(notify_systemd("READY=1", &error), NotifyResult::kFailed);
  ::unsetenv("NOTIFY_SOCKET");
}

}  // namespace
}  // namespace gaitcast::runtime
