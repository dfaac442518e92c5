#include "prediction/request_handler.hpp"

#include <cmath>
#include <string_view>

namespace gaitcast::prediction {

namespace {
constexpr std::uint32_t kKnownSignals =
    msg::SIGNAL_ANGLE | msg::SIGNAL_VELOCITY | msg::SIGNAL_ACCELERATION | msg::SIGNAL_JERK;

const char* not_usable_reason(msg::EstimatorMode mode) {
  switch (mode) {
    case msg::ESTIMATOR_WAITING_FOR_DATA: return "estimator waiting for data";
    case msg::ESTIMATOR_INITIALIZING: return "estimator initializing";
    case msg::ESTIMATOR_NOT_WALKING: return "subject not walking";
    case msg::ESTIMATOR_TRACKING: return "estimate not locked";
  }
  return "estimate not usable";
}
}  // namespace

RequestHandler::RequestHandler(const Predictor& predictor, const SubjectStore& store, double max_age_s,
                               double max_horizon_s)
    : predictor_(predictor),
      store_(store),
      max_age_ns_(static_cast<std::int64_t>(max_age_s * 1e9)),
      max_horizon_s_(max_horizon_s),
      pool_(msg::MAX_HORIZONS) {}

bool RequestHandler::answer(const msg::HorizonRequest& rq, std::int64_t now, msg::HorizonReply& reply) {
  reply.client_id(rq.client_id());
  reply.request_id(rq.request_id());
  reply.subject_id(rq.subject_id());
  reply.request_mono_ns(rq.request_mono_ns());
  reply.predictions().clear();
  reply.state_seq(0);
  reply.state_stamp_ns(0);
  reply.estimate_age_ns(0);
  reply.locked(false);
  reply.bridging_gap(false);
  reply.angle_valid().fill(false);
  reply.signal_mask(0);
  reply.detail("");
  auto bad = [&](const char* detail) {
    reply.status(msg::REPLY_BAD_REQUEST);
    reply.detail(detail);
    return false;
  };
  if (rq.client_id().size() == 0) return bad("empty client_id");
  if (rq.subject_id().size() == 0) return bad("empty subject_id");
  if (rq.horizons_s().empty()) return bad("no horizons");
  for (double h : rq.horizons_s()) {
    if (!std::isfinite(h) || h < 0.0 || h > max_horizon_s_) return bad("horizon outside [0, max_horizon_s]");
  }
  if (rq.signal_mask() == 0 || (rq.signal_mask() & ~kKnownSignals) != 0) return bad("signal_mask empty or unknown bits");

  const std::string_view id(rq.subject_id().c_str(), rq.subject_id().size());
  if (!store_.snapshot(id, snapshot_)) {
    reply.status(msg::REPLY_UNKNOWN_SUBJECT);
    reply.detail("no estimate of this subject received");
    return true;
  }
  const std::int64_t age = now - snapshot_.receipt_mono_ns;
  reply.state_seq(snapshot_.state_seq);
  reply.state_stamp_ns(snapshot_.stamp_ns);
  reply.estimate_age_ns(age);
  reply.locked(snapshot_.locked);
  reply.bridging_gap(snapshot_.bridging_gap);
  if (age > max_age_ns_) {
    reply.status(msg::REPLY_ESTIMATE_STALE);
    reply.detail("latest estimate older than max_age_s");
    return true;
  }
  if (!snapshot_.usable) {
    reply.status(msg::REPLY_NO_ESTIMATE_YET);
    reply.detail(not_usable_reason(snapshot_.mode));
    return true;
  }
  reply.status(msg::REPLY_OK);
  reply.signal_mask(rq.signal_mask());
  for (int c = 0; c < kChannels; ++c) reply.angle_valid()[static_cast<std::size_t>(c)] = (snapshot_.angle_valid >> c) & 1u;
  auto& out = reply.predictions();
  out.assign(pool_.begin(), pool_.begin() + static_cast<std::ptrdiff_t>(rq.horizons_s().size()));
  for (std::size_t i = 0; i < out.size(); ++i) {
    predictor_.predict(snapshot_.est, snapshot_.angle_rad, rq.horizons_s()[i], prediction_);
    svc::to_msg(prediction_, rq.signal_mask(), snapshot_.stamp_ns, snapshot_.angle_valid, out[i]);
  }
  return true;
}

}  // namespace gaitcast::prediction
