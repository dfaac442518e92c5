#include "runtime/shm_cleanup.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace gaitcast::runtime {

namespace {

constexpr std::string_view kPrefix = "fastrtps_";
constexpr std::string_view kPortPrefix = "fastrtps_port";
constexpr std::string_view kLockSuffix = "_el";

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }
bool ends_with(std::string_view s, std::string_view x) {
  return s.size() >= x.size() && s.substr(s.size() - x.size()) == x;
}

void remove_file(const std::filesystem::path& path, ShmCleanupReport& report) {
  std::error_code ec;
  if (std::filesystem::remove(path, ec)) {
    report.removed.push_back(path.filename().string());
  } else if (ec) {
    ++report.errors;
  }
}

}  // namespace

ShmCleanupReport clean_stale_fastdds_shm(const std::filesystem::path& dir) {
  ShmCleanupReport report;
  std::vector<std::string> locks;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (starts_with(name, kPrefix) && ends_with(name, kLockSuffix)) locks.push_back(name);
  }
  if (ec) {
    ++report.errors;
    return report;
  }

  for (const std::string& lock_name : locks) {
    const std::filesystem::path lock_path = dir / lock_name;
    // O_RDONLY suffices for flock; never O_CREAT: a vanished file was cleaned by its owner.
    const int fd = ::open(lock_path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      if (errno != ENOENT) ++report.errors;
      continue;
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      if (errno == EWOULDBLOCK) {
        ++report.in_use;
      } else {
        ++report.errors;
      }
      ::close(fd);
      continue;
    }
    // Stale. Remove the data file first, then the lock file, while still holding the lock so
    // a concurrent cleaner sees it as in use.
    const std::string base = lock_name.substr(0, lock_name.size() - kLockSuffix.size());
    ++report.stale_sets;
    remove_file(dir / base, report);
    if (starts_with(base, kPortPrefix)) remove_file(dir / ("sem." + base + "_mutex"), report);
    remove_file(lock_path, report);
    ::close(fd);
  }
  return report;
}

}  // namespace gaitcast::runtime
