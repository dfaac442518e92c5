#include "runtime/file_security.hpp"

#include <fcntl.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace gaitcast::runtime {

namespace {

std::string user_name(uid_t uid) {
  passwd pw{};
  passwd* found = nullptr;
  std::vector<char> buf(16384);
  if (getpwuid_r(uid, &pw, buf.data(), buf.size(), &found) == 0 && found != nullptr) return found->pw_name;
  return "";
}

std::string describe_uid(uid_t uid) {
  const std::string name = user_name(uid);
  return "uid " + std::to_string(uid) + (name.empty() ? "" : " (" + name + ")");
}

std::string octal_mode(mode_t mode) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(mode & 07777));
  return buf;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// The file as named, plus what it resolves to when it is a symbolic link.
struct Subject {
  std::string path;
  std::string target;  ///< realpath() when `path` is a symlink, else empty
  std::string what;

  std::string name() const {
    return what + " " + quoted(path) + (target.empty() ? "" : " (a symlink to " + quoted(target) + ")");
  }
  /// The file actually read: the link's target, or the path itself.
  const std::string& real() const { return target.empty() ? path : target; }
  [[noreturn]] void refuse(const std::string& reason, const std::string& text) const {
    throw FileSecurityError(path, reason, name() + " refused: " + text);
  }
};

Subject describe(const std::string& path, const std::string& what) {
  Subject s{path, "", what};
  struct stat lst {};
  if (lstat(path.c_str(), &lst) != 0) {
    const int err = errno;
    s.refuse(err == ENOENT ? "not_found" : "unreadable",
             std::string(err == ENOENT ? "it does not exist" : "cannot inspect it: ") +
                 (err == ENOENT ? "" : std::strerror(err)));
  }
  if (S_ISLNK(lst.st_mode)) {
    char resolved[PATH_MAX];
    if (realpath(path.c_str(), resolved) == nullptr) {
      const int err = errno;
      s.refuse(err == ENOENT ? "not_found" : "unreadable",
               std::string("it is a symlink that does not resolve: ") + std::strerror(err));
    }
    s.target = resolved;
  }
  return s;
}

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// Anyone may rename or replace entries of a world-writable folder unless it is sticky
// (like /tmp, where only an entry's owner may).
void check_folder(const Subject& s, const std::string& file) {
  const std::string dir = folder_of(file);
  struct stat st {};
  if (stat(dir.c_str(), &st) != 0) return;  // the file itself was found; nothing to add
  if ((st.st_mode & S_IWOTH) && !(st.st_mode & S_ISVTX)) {
    s.refuse("unsafe_folder", "its folder " + quoted(dir) + " is world-writable (mode " + octal_mode(st.st_mode) +
                                  ") without the sticky bit, so anyone can replace the file; fix: chmod o-w " +
                                  quoted(dir));
  }
}

void check_stat(const Subject& s, const struct stat& st, const FileTrust& trust) {
  if (!S_ISREG(st.st_mode)) s.refuse("not_regular", "not a regular file");
  if (st.st_mode & S_IWOTH) {
    s.refuse("world_writable", "it is world-writable (mode " + octal_mode(st.st_mode) +
                                   "), anyone could have changed it; fix: chmod o-w " + quoted(s.real()));
  }
  if (trust.running_as_root) {
    const bool by_service = trust.service_uid && st.st_uid == *trust.service_uid;
    if (st.st_uid != 0 && !by_service) {
      std::string allowed = "root";
      if (trust.service_uid) {
        allowed += " or " + (trust.service_user.empty() ? std::string("the service user") : trust.service_user) +
                   " (uid " + std::to_string(*trust.service_uid) + ")";
      }
      s.refuse("untrusted_owner", "it is owned by " + describe_uid(st.st_uid) +
                                      "; running as root, only files owned by " + allowed +
                                      " are trusted; fix: chown root " + quoted(s.real()));
    }
  }
  check_folder(s, s.path);
  if (!s.target.empty()) check_folder(s, s.target);
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) close(fd);
  }
};

}  // namespace

FileTrust file_trust_for_process(const std::string& service_user) {
  FileTrust t;
  t.running_as_root = geteuid() == 0;
  t.service_user = service_user;
  passwd pw{};
  passwd* found = nullptr;
  std::vector<char> buf(16384);
  if (!service_user.empty() && getpwnam_r(service_user.c_str(), &pw, buf.data(), buf.size(), &found) == 0 &&
      found != nullptr) {
    t.service_uid = found->pw_uid;
  }
  return t;
}

void check_trusted_file(const std::string& path, const std::string& what, const FileTrust& trust) {
  const Subject s = describe(path, what);
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) s.refuse("unreadable", std::string("cannot inspect it: ") + std::strerror(errno));
  check_stat(s, st, trust);
}

std::string read_trusted_file(const std::string& path, const std::string& what, const FileTrust& trust,
                              std::size_t max_bytes) {
  const Subject s = describe(path, what);
  // O_NONBLOCK: opening a FIFO must not hang; it is refused as not regular right after.
  Fd f;
  f.fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (f.fd < 0) s.refuse("unreadable", std::string("cannot open it: ") + std::strerror(errno));
  struct stat st {};
  if (fstat(f.fd, &st) != 0) s.refuse("unreadable", std::string("cannot inspect it: ") + std::strerror(errno));
  check_stat(s, st, trust);  // the file actually opened, not whatever the path names now
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    s.refuse("unreadable", "it is " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                               std::to_string(max_bytes));
  }
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = read(f.fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) s.refuse("unreadable", std::string("read failed: ") + std::strerror(errno));
    if (n == 0) s.refuse("unreadable", "it shrank while being read");
    done += static_cast<std::size_t>(n);
  }
  return text;
}

}  // namespace gaitcast::runtime
