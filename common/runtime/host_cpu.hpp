#pragma once
/// @file host_cpu.hpp
/// The host's idle CPU share from /proc/stat (Linux): the signal of G31a's automatic step
/// budget (docs/method.md), which decimates before the host's cores are saturated.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace gaitcast::runtime {

/// Cumulative jiffies of the aggregate "cpu" line: idle (idle + iowait) and total.
struct CpuTimes {
  std::uint64_t idle = 0, total = 0;
};

/// Parses the first line of /proc/stat ("cpu  user nice system idle iowait irq softirq steal
/// ..."); nullopt if it is not such a line (fewer than 4 numbers, junk, overflow).
std::optional<CpuTimes> parse_proc_stat_cpu(std::string_view line);

/// Idle fraction of all cores between successive calls.
class HostCpuIdle {
 public:
  explicit HostCpuIdle(std::string path = "/proc/stat") : path_(std::move(path)) {}
  /// In [0, 1]; nullopt on the first call, when the file cannot be read or parsed, or when no
  /// time has passed since the last call.
  std::optional<double> sample();

 private:
  std::string path_;
  std::optional<CpuTimes> last_;
};

}  // namespace gaitcast::runtime
