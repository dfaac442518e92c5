#include "runtime/sd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace gaitcast::runtime {

NotifyResult notify_systemd(std::string_view state, std::string* error) {
  const char* path = std::getenv("NOTIFY_SOCKET");
  if (!path || !*path) return NotifyResult::kNotConfigured;
  auto fail = [&](const std::string& why) {
    if (error) *error = "NOTIFY_SOCKET '" + std::string(path) + "': " + why;
    return NotifyResult::kFailed;
  };
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::size_t len = std::strlen(path);
  if ((path[0] != '/' && path[0] != '@') || len >= sizeof addr.sun_path) {
    return fail("not an absolute path or abstract socket name that fits sockaddr_un");
  }
  std::memcpy(addr.sun_path, path, len);
  if (path[0] == '@') addr.sun_path[0] = '\0';  // abstract namespace
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return fail(std::strerror(errno));
  const auto addr_len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + len);
  const ssize_t n = ::sendto(fd, state.data(), state.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&addr), addr_len);
  const int err = errno;
  ::close(fd);
  if (n < 0) return fail(std::strerror(err));
  if (static_cast<std::size_t>(n) != state.size()) return fail("short write");
  return NotifyResult::kSent;
}

}  // namespace gaitcast::runtime
