#pragma once
// Test helpers: temporary folders, small valid trial texts, and catching TrialFormatError.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "data/trial_io.hpp"

namespace gaitcast::test {

/// A fresh folder under ::testing::TempDir(), removed when the object goes out of scope.
class TempFolder {
 public:
  TempFolder() {
    std::string tmpl = ::testing::TempDir() + "gaitcast_io_XXXXXX";
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = file(name);
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

inline const char* kHeader = "time_s,hip_l,knee_l,ankle_l,hip_r,knee_r,ankle_r";

/// Printed as real exporters do: %g, 6 significant digits (0.00833333 at 120 Hz).
inline std::string g6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// Data rows (no header) of a smooth trial: n samples at rate_hz, degrees.
inline std::vector<std::string> angle_rows(int n = 300, double rate_hz = 120.0) {
  std::vector<std::string> rows;
  for (int i = 0; i < n; ++i) {
    const double t = i / rate_hz;
    const double w = 2.0 * kPi * t;
    std::string r = g6(t);
    const double v[6] = {20 * std::sin(w), 30 + 30 * std::sin(w + 1), 5 * std::cos(w),
                         20 * std::sin(w + kPi), 30 + 30 * std::sin(w + 1 + kPi), 5 * std::cos(w + kPi)};
    for (double x : v) r += "," + g6(x);
    rows.push_back(r);
  }
  return rows;
}

inline std::string join_rows(const std::vector<std::string>& rows, const std::string& header = kHeader,
                             const char* eol = "\n") {
  std::string out = header.empty() ? "" : header + eol;
  for (const auto& r : rows) out += r + eol;
  return out;
}

/// Events for the 2.49 s trial of angle_rows(): two left strides (IC 0.1, 1.1, 2.1), one right (0.6, 1.6).
inline std::string good_events() {
  return "time_s,side,event\n"
         "0.1,L,IC\n0.2,L,FF\n0.5,L,HO\n0.7,L,TO\n"
         "0.6,R,IC\n0.7,R,FF\n1.0,R,HO\n1.2,R,TO\n"
         "1.1,L,IC\n1.2,L,FF\n1.5,L,HO\n1.7,L,TO\n"
         "1.6,R,IC\n1.7,R,FF\n2.0,R,HO\n2.2,R,TO\n"
         "2.1,L,IC\n";
}

/// Runs `f` and returns the TrialFormatError it throws (a test failure if it throws nothing).
template <class F>
std::optional<TrialFormatError> format_error(F&& f) {
  try {
    f();
  } catch (const TrialFormatError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected TrialFormatError, got another exception: " << e.what();
    return std::nullopt;
  }
  ADD_FAILURE() << "expected TrialFormatError, nothing was thrown";
  return std::nullopt;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace gaitcast::test
