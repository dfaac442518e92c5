#pragma once
// A child process for the system tests: started from build/bin with its output in a log file,
// signalled and reaped by pid (never by name). The destructor SIGKILLs a child still running.
//
// Network safety: the child's environment drops every variable that could select a
// networked DDS profile (GAITCAST_DDS_PROFILE, FASTRTPS_DEFAULT_PROFILES_FILE,
// ROS_DISCOVERY_SERVER, ...), so the services use the loopback-only QoS built in code.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace gaitcast::system_test {

class Process {
 public:
  /// Starts bin_dir()/program with args; stdout and stderr go to `log_path`.
  Process(const std::string& program, const std::vector<std::string>& args, const std::string& log_path);
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void signal(int sig);
  /// Exit code (or 128 + signal) once the process ended within `timeout`; nullopt otherwise.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  const std::string& log_path() const { return log_; }
  std::string log() const;

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string log_;
};

/// Folder of the built executables (build/bin).
std::string bin_dir();
/// A fresh temporary folder for one test (removed by the caller if wanted).
std::string make_temp_dir(const std::string& tag);
/// Runs program to completion (timeout), returns its exit code; output into `log_path`.
int run_to_completion(const std::string& program, const std::vector<std::string>& args, const std::string& log_path,
                      std::chrono::milliseconds timeout);
std::string read_file(const std::string& path);
/// /dev/shm/fastrtps_* files the process has open or mapped.
std::vector<std::string> shm_files_of(pid_t pid);
/// Gives the calling thread, and every process it starts afterwards, a /dev/shm of its own (a
/// new mount namespace with an empty tmpfs there). For tests about /dev/shm itself: every
/// service removes any dead process's Fast DDS files at start, so a service of a test running
/// in parallel would otherwise clean up (or leave) files this test is watching. Needs root or
/// CAP_SYS_ADMIN; returns an empty string on success, else why it could not.
std::string use_private_dev_shm();

}  // namespace gaitcast::system_test
