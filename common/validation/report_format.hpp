#pragma once
/// @file report_format.hpp
/// @brief One way to print a metrics.json number in the reports: "–" for null/NaN (an empty cell).

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace gaitcast::validation {

inline std::string format_number(const nlohmann::json& v, const char* fmt = "%.1f") {
  if (!v.is_number()) return "–";
  const double x = v.get<double>();
  if (!std::isfinite(x)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

}  // namespace gaitcast::validation
