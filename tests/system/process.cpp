#include "process.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace gaitcast::system_test {

namespace {
bool dropped_variable(const std::string& entry) {
  static const char* kDropped[] = {"GAITCAST_DDS_PROFILE=", "GAITCAST_DDS_DOMAIN=", "GAITCAST_DDS_TRANSPORTS=",
                                   "FASTRTPS_DEFAULT_PROFILES_FILE=", "FASTDDS_DEFAULT_PROFILES_FILE=",
                                   "ROS_DISCOVERY_SERVER="};
  for (const char* prefix : kDropped) {
    if (entry.rfind(prefix, 0) == 0) return true;
  }
  return false;
}
}  // namespace

std::string bin_dir() { return GAITCAST_BIN_DIR; }

std::string make_temp_dir(const std::string& tag) {
  std::string pattern = (std::filesystem::temp_directory_path() / ("gaitcast-" + tag + "-XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

Process::Process(const std::string& program, const std::vector<std::string>& args, const std::string& log_path)
    : log_(log_path) {
  const std::string path = bin_dir() + "/" + program;
  std::vector<std::string> argv_store{path};
  argv_store.insert(argv_store.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_store) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_store;
  for (char** e = environ; *e != nullptr; ++e) {
    if (!dropped_variable(*e)) env_store.emplace_back(*e);
  }
  std::vector<char*> envp;
  for (auto& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const int rc = posix_spawn(&pid_, path.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + path + ": " + std::strerror(rc));
}

Process::~Process() {
  if (running()) {
    ::kill(pid_, SIGKILL);
    wait(std::chrono::seconds(5));
  }
}

bool Process::running() {
  if (status_) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == 0) return true;
  status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return false;
}

void Process::signal(int sig) {
  if (running()) ::kill(pid_, sig);
}

std::optional<int> Process::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status_;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Process::log() const { return read_file(log_); }

int run_to_completion(const std::string& program, const std::vector<std::string>& args, const std::string& log_path,
                      std::chrono::milliseconds timeout) {
  Process p(program, args, log_path);
  const auto code = p.wait(timeout);
  return code ? *code : -1;
}

std::vector<std::string> shm_files_of(pid_t pid) {
  std::set<std::string> files;
  const std::string prefix = "/dev/shm/fastrtps_";
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto pos = line.find(prefix);
    if (pos != std::string::npos) files.insert(line.substr(pos));
  }
  std::error_code ec;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    std::error_code link_ec;
    const std::string target = std::filesystem::read_symlink(fd.path(), link_ec).string();
    if (!link_ec && target.rfind(prefix, 0) == 0) files.insert(target);
  }
  return {files.begin(), files.end()};
}

std::string use_private_dev_shm() {
  // The namespace is the calling thread's (unshare implies CLONE_FS); posix_spawn from this
  // thread passes it on. Mounts are made private first so the tmpfs never propagates back.
  if (::unshare(CLONE_NEWNS) != 0) return std::string("unshare(CLONE_NEWNS): ") + std::strerror(errno);
  if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) {
    return std::string("making mounts private: ") + std::strerror(errno);
  }
  if (::mount("gaitcast-test-shm", "/dev/shm", "tmpfs", MS_NOSUID | MS_NODEV, "mode=1777,size=512m") != 0) {
    return std::string("mounting a tmpfs on /dev/shm: ") + std::strerror(errno);
  }
  return {};
}

}  // namespace gaitcast::system_test
