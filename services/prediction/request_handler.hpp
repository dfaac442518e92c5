#pragma once
/// @file request_handler.hpp
/// @brief Answers one HorizonRequest from a subject's latest state: the reply statuses and
/// their rules (docs/services.md, "Horizon replies").
///
///   bad request       empty ids, no horizons, a horizon not in [0, max_horizon_s], an
///                     empty or unknown signal mask (detail says which);
///   unknown subject   no estimate of this subject has been received (or it was forgotten);
///   estimate stale    the latest estimate was received more than max_age_s ago (estimator
///                     gone, or stalled): no predictions, never old data as if fresh;
///   no estimate yet   the latest estimate is fresh but not usable (initializing, not
///                     walking, diverged); detail says which;
///   ok                predictions at state stamp + horizon, in request order.
/// Thread-compatible: one handler per request worker (it owns its scratch).

#include <cstdint>
#include <vector>

#include <gaitcast.h>

#include "estimation/predictor.hpp"
#include "svc/conversions.hpp"
#include "prediction/subject_store.hpp"

namespace gaitcast::prediction {

class RequestHandler {
 public:
  RequestHandler(const Predictor& predictor, const SubjectStore& store, double max_age_s, double max_horizon_s);

  /// Fills `reply` (ids copied from the request). Returns false for a bad request.
  bool answer(const msg::HorizonRequest& request, std::int64_t now_mono_ns, msg::HorizonReply& reply);

 private:
  const Predictor& predictor_;
  const SubjectStore& store_;
  std::int64_t max_age_ns_;
  double max_horizon_s_;
  StateSnapshot snapshot_;
  HorizonPrediction prediction_;
  /// Built once: replies copy from it, because fastddsgen's default constructor registers
  /// every TypeObject (slow) and copies do not.
  std::vector<msg::HorizonPrediction> pool_;
};

}  // namespace gaitcast::prediction
