#include "runtime/stop_signal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <stdexcept>

namespace gaitcast::runtime {

namespace {

static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

constexpr int kSignals[] = {SIGINT, SIGTERM};
constexpr unsigned char kQuitWatcher = 0xFF;

std::atomic<int> g_pipe_write{-1};
std::atomic<int> g_signal_count{0};
std::atomic<bool> g_instance{false};
struct sigaction g_previous[2];

extern "C" void on_signal(int sig) {
  const int saved_errno = errno;
  if (g_signal_count.fetch_add(1) >= 1) {
    // Second signal: the user insists. Default action (terminate) for this signal.
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  } else {
    const unsigned char byte = static_cast<unsigned char>(sig);
    const int fd = g_pipe_write.load();
    if (fd >= 0) {
      [[maybe_unused]] const ssize_t n = ::write(fd, &byte, 1);
    }
  }
  errno = saved_errno;
}

}  // namespace

StopSignal::StopSignal() {
  if (g_instance.exchange(true)) throw std::runtime_error("only one StopSignal per process");
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    g_instance = false;
    throw std::runtime_error("StopSignal: pipe2 failed");
  }
  pipe_read_ = fds[0];
  g_pipe_write = fds[1];
  g_signal_count = 0;

  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // other threads' blocking calls resume instead of failing
  for (int i = 0; i < 2; ++i) {
    if (::sigaction(kSignals[i], &action, &g_previous[i]) != 0) {
      for (int j = 0; j < i; ++j) ::sigaction(kSignals[j], &g_previous[j], nullptr);
      ::close(fds[0]);
      ::close(g_pipe_write.exchange(-1));
      g_instance = false;
      throw std::runtime_error("StopSignal: sigaction failed");
    }
  }
  // A signal arriving before the watcher runs waits in the pipe.
  watcher_ = std::thread([this] { watch(); });
}

StopSignal::~StopSignal() {
  for (int i = 0; i < 2; ++i) ::sigaction(kSignals[i], &g_previous[i], nullptr);
  const int fd = g_pipe_write.exchange(-1);
  const unsigned char byte = kQuitWatcher;
  [[maybe_unused]] const ssize_t n = ::write(fd, &byte, 1);
  watcher_.join();
  ::close(fd);
  ::close(pipe_read_);
  g_instance = false;
}

void StopSignal::watch() {
  for (;;) {
    unsigned char byte = 0;
    const ssize_t n = ::read(pipe_read_, &byte, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0 || byte == kQuitWatcher) return;
    trigger(byte);
  }
}

void StopSignal::request_stop() { trigger(0); }

void StopSignal::trigger(int signal_number) {
  std::vector<std::function<void()>> callbacks;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_.load()) return;
    signal_ = signal_number;
    stopped_ = true;
    callbacks.swap(callbacks_);
  }
  for (auto& cb : callbacks) cb();
  // Waiters wake only after the callbacks ran, so they see their effects.
  {
    std::lock_guard<std::mutex> lock(mutex_);
    callbacks_done_ = true;
  }
  cv_.notify_all();
}

bool StopSignal::wait_for(std::chrono::steady_clock::duration timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, [this] { return callbacks_done_; });
}

void StopSignal::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return callbacks_done_; });
}

void StopSignal::on_stop(std::function<void()> callback) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!stopped_.load()) {
      callbacks_.push_back(std::move(callback));
      return;
    }
  }
  callback();  // already stopping: run at once
}

}  // namespace gaitcast::runtime
