#pragma once
/// @file prediction_config.hpp
/// @brief Settings of gaitcast-prediction (keys in docs/services.md).

#include <string>

#include "runtime/config_schema.hpp"
#include "svc/service_config.hpp"
#include "estimation/predictor.hpp"

namespace gaitcast::prediction {

struct PredictionConfig {
  svc::CommonConfig common;
  std::string model;            ///< the estimator's model file; required (model_id must match)
  /// A subject's latest estimate older than this (receipt to reply) is stale: replies say
  /// REPLY_ESTIMATE_STALE and carry no predictions, s. 0.01..60.
  double max_age_s = 0.25;
  double max_horizon_s = 2.0;   ///< longest horizon answered, s; longer ones are bad requests
  int max_subjects = 256;       ///< subjects kept at once
  double subject_timeout_s = 60.0;  ///< forget a subject without estimates this long, s
  std::string event_rule = "grace";  ///< "grace" or "next-cycle" (eq. 36)
  double event_grace = 0.1;     ///< cycles, for the grace rule
  int request_workers = 1;      ///< threads answering horizon requests
  int queue_depth = 1024;       ///< queued states / requests before the oldest is dropped
  double monitor_hz = 25.0;     ///< G55: rate of gaitcast/monitor/gait_events per subject, Hz (0 = off)
};

void add_keys(runtime::ConfigSchema& schema, PredictionConfig& config);
void validate(const PredictionConfig& config);
PredictorConfig predictor_config(const PredictionConfig& config);

}  // namespace gaitcast::prediction
