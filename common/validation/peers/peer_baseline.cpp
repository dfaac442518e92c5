#include "validation/peers/peer_baseline.hpp"

#include <cmath>

namespace gaitcast::validation {

double next_occurrence_s(double t_last_s, double period_s, double t_now_s, double grace) {
  // G23: k >= 1 whole periods after the last occurrence, the first not older than grace·T.
  const double k = std::max(1.0, std::ceil((t_now_s - grace * period_s - t_last_s) / period_s));
  return t_last_s + k * period_s;
}

}  // namespace gaitcast::validation
