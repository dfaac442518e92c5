#pragma once
/// @file file_security.hpp
/// @brief Refuses model and configuration files that someone other than the operator could
/// have written (docs/reliability.md, "Security checks").
///
/// A service that loads its gait model or configuration from a file others can write runs
/// whatever they put there. Refused, with an error naming the file and the reason:
/// - a file that is not a regular file (a directory, a FIFO, a device);
/// - a world-writable file (mode o+w);
/// - a file in a world-writable folder without the sticky bit (anyone can replace it);
/// - when the process runs as root: a file not owned by root or by the service user.
/// A symbolic link is followed and its final target is checked (the link's own mode means
/// nothing on Linux); the message then names both the link and the target.
///
/// Use read_trusted_file() where possible: it checks the file it has opened (fstat on the
/// descriptor), so the file cannot be swapped between the check and the read.

#include <optional>
#include <stdexcept>
#include <string>
#include <sys/types.h>

namespace gaitcast::runtime {

/// Who may own the files a service trusts.
struct FileTrust {
  /// The ownership rule applies only to root (a non-root service can only be fooled by files
  /// it could also have written itself, or world-writable ones).
  bool running_as_root = false;
  /// uid of the service user (e.g. "gaitcast" from deploy/systemd/gaitcast.sysusers.conf);
  /// root (uid 0) is always accepted as owner.
  std::optional<uid_t> service_uid;
  /// Its name, for messages.
  std::string service_user;
};

/// The rule for this process: running_as_root = (geteuid() == 0); service_uid from the
/// account `service_user` when it exists (when it does not, only root-owned files pass as root).
FileTrust file_trust_for_process(const std::string& service_user = "gaitcast");

class FileSecurityError : public std::runtime_error {
 public:
  FileSecurityError(std::string path, std::string reason, const std::string& message)
      : std::runtime_error(message), path_(std::move(path)), reason_(std::move(reason)) {}
  const std::string& path() const { return path_; }
  /// Short stable reason: "not_found", "not_regular", "world_writable", "unsafe_folder",
  /// "untrusted_owner", "unreadable".
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  std::string reason_;
};

/// Checks `path` (what: "model file", "config file", used in messages). Throws
/// FileSecurityError. For callers that must open the file themselves by path.
void check_trusted_file(const std::string& path, const std::string& what, const FileTrust& trust);

/// Opens `path`, checks the opened file as above and returns its contents (at most
/// `max_bytes`). Throws FileSecurityError.
std::string read_trusted_file(const std::string& path, const std::string& what, const FileTrust& trust,
                              std::size_t max_bytes = std::size_t{1} << 28);

}  // namespace gaitcast::runtime
