#pragma once
/// @file stop_signal.hpp
/// @brief SIGINT/SIGTERM -> a stop flag and a wake-up of whoever waits for it.
///
///   int main() {
///     runtime::StopSignal stop;            // installs the handlers
///     App app(config);                     // DDS entities etc.
///     while (!stop.wait_for(100ms)) app.tick();
///   }                                      // app's destructor deletes every DDS entity
///
/// The handler itself only stores the signal number and writes one byte to a pipe
/// (async-signal-safe); a watcher thread reads it, sets the flag, wakes waiters and runs the
/// on_stop callbacks. A second signal while stopping restores the default action and
/// re-raises it, so a hung shutdown can still be interrupted (Ctrl-C twice).
/// One StopSignal per process at a time.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace gaitcast::runtime {

class StopSignal {
 public:
  /// Throws std::runtime_error if another StopSignal exists or the handlers cannot be set.
  StopSignal();
  /// Restores the previous SIGINT/SIGTERM dispositions.
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  bool stop_requested() const { return stopped_.load(); }
  /// Same effect as a signal, from code (e.g. a fatal error in a worker).
  void request_stop();
  /// Blocks until stop is requested (and the on_stop callbacks have run) or `timeout` passes;
  /// true when stopping.
  bool wait_for(std::chrono::steady_clock::duration timeout);
  void wait();
  /// The signal that requested the stop (SIGINT, SIGTERM), or 0 if request_stop() did.
  int signal_number() const { return signal_.load(); }
  /// `callback` runs once, on the watcher thread (or in request_stop's caller), when stop is
  /// requested; e.g. to close a queue that a worker blocks on. Register before waiting.
  void on_stop(std::function<void()> callback);

 private:
  void watch();
  void trigger(int signal_number);

  std::atomic<bool> stopped_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::function<void()>> callbacks_;
  bool callbacks_done_ = false;  // guarded by mutex_; what wait()/wait_for() wait for
  int pipe_read_ = -1;
  std::thread watcher_;
};

}  // namespace gaitcast::runtime
