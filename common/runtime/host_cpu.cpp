#include "runtime/host_cpu.hpp"

#include <charconv>
#include <fstream>

namespace gaitcast::runtime {

std::optional<CpuTimes> parse_proc_stat_cpu(std::string_view line) {
  constexpr std::string_view kTag = "cpu ";
  if (line.substr(0, kTag.size()) != kTag) return std::nullopt;
  const char* p = line.data() + kTag.size();
  const char* end = line.data() + line.size();
  CpuTimes t;
  int fields = 0;
  while (p < end) {
    while (p < end && *p == ' ') ++p;
    if (p == end || *p == '\n') break;
    std::uint64_t v = 0;
    const auto r = std::from_chars(p, end, v);
    if (r.ec != std::errc()) return std::nullopt;
    p = r.ptr;
    if (t.total + v < t.total) return std::nullopt;
    t.total += v;
    if (fields == 3 || fields == 4) t.idle += v;  // idle, iowait
    ++fields;
  }
  if (fields < 4) return std::nullopt;
  return t;
}

std::optional<double> HostCpuIdle::sample() {
  std::ifstream in(path_);
  std::string line;
  if (!in || !std::getline(in, line)) return std::nullopt;
  const std::optional<CpuTimes> now = parse_proc_stat_cpu(line);
  if (!now) return std::nullopt;
  const std::optional<CpuTimes> before = last_;
  last_ = now;
  if (!before || now->total <= before->total || now->idle < before->idle) return std::nullopt;
  const double idle = static_cast<double>(now->idle - before->idle) / static_cast<double>(now->total - before->total);
  return idle > 1.0 ? 1.0 : idle;
}

}  // namespace gaitcast::runtime
