#include "convert.hpp"

namespace gaitcast::client::detail {

template <class Dst, class Src>
void copy_array(Dst& dst, const Src& src) {
  for (std::size_t i = 0; i < dst.size(); ++i) dst[i] = src[i];
}

Events to_events(const msg::GaitEvents& e, std::int64_t received_mono_ns) {
  Events out;
  out.seq = e.seq();
  out.stamp_ns = e.stamp_ns();
  out.received_mono_ns = received_mono_ns;
  out.joint_publish_mono_ns = e.joint_publish_mono_ns();
  out.locked = e.locked();
  out.bridging_gap = e.bridging_gap();
  for (std::size_t leg = 0; leg < out.legs.size(); ++leg) {
    const auto& in = e.legs()[leg];
    out.legs[leg].phase = in.phase();
    for (std::size_t k = 0; k < out.legs[leg].events.size(); ++k) {
      const auto& ev = in.events()[k];
      out.legs[leg].events[k] = {ev.available(), ev.time_to_next_s(), ev.time_to_next_std_s(), ev.predicted_stamp_ns()};
    }
  }
  return out;
}

GaitState to_state(const msg::GaitState& s, std::int64_t received_mono_ns) {
  GaitState out;
  out.seq = s.seq();
  out.stamp_ns = s.stamp_ns();
  out.received_mono_ns = received_mono_ns;
  const auto mode = static_cast<int>(s.mode());
  out.mode = mode >= 0 && mode <= 3 ? static_cast<EstimatorMode>(mode) : EstimatorMode::kWaitingForData;
  out.locked = s.locked();
  out.bridging_gap = s.bridging_gap();
  out.conforming = s.conforming();
  out.v_hz = s.v_hz();
  out.v_std_hz = s.v_std_hz();
  out.s_l = s.s_l();
  out.s_r = s.s_r();
  out.s_l_std = s.s_l_std();
  out.s_r_std = s.s_r_std();
  copy_array(out.angle_rad, s.angle_rad());
  copy_array(out.angle_valid, s.angle_valid());
  out.compute_ns = s.compute_ns();
  out.sensed_events_used = s.sensed_events_used();
  return out;
}

ServiceHealth to_health(const msg::ServiceStatus& s, std::int64_t received_mono_ns) {
  ServiceHealth out;
  out.service = s.service();
  out.instance = s.instance();
  out.detail = s.detail();
  const auto health = static_cast<int>(s.health());
  out.health = health >= 0 && health <= 4 ? static_cast<Health>(health) : Health::kFailed;
  out.received_mono_ns = received_mono_ns;
  out.uptime_ns = s.uptime_ns();
  out.subjects = s.subjects();
  out.received = s.received();
  out.rejected = s.rejected();
  out.dropped = s.dropped();
  out.published = s.published();
  out.latency_p50_ns = s.latency_p50_ns();
  out.latency_p99_ns = s.latency_p99_ns();
  return out;
}

Horizon to_horizon(const msg::HorizonReply& r, std::int64_t received_mono_ns) {
  Horizon out;
  out.state_seq = r.state_seq();
  out.state_stamp_ns = r.state_stamp_ns();
  out.estimate_age_ns = r.estimate_age_ns();
  out.round_trip_ns = received_mono_ns - r.request_mono_ns();
  out.locked = r.locked();
  out.bridging_gap = r.bridging_gap();
  copy_array(out.angle_valid, r.angle_valid());
  out.signal_mask = r.signal_mask();
  out.points.reserve(r.predictions().size());
  for (const auto& p : r.predictions()) {
    HorizonPoint q;
    q.horizon_s = p.horizon_s();
    q.target_stamp_ns = p.target_stamp_ns();
    copy_array(q.angle_rad, p.angle_rad());
    copy_array(q.angle_std_rad, p.angle_std_rad());
    copy_array(q.velocity_rad_s, p.velocity_rad_s());
    copy_array(q.velocity_std_rad_s, p.velocity_std_rad_s());
    copy_array(q.acceleration_rad_s2, p.acceleration_rad_s2());
    copy_array(q.acceleration_std_rad_s2, p.acceleration_std_rad_s2());
    copy_array(q.jerk_rad_s3, p.jerk_rad_s3());
    copy_array(q.jerk_std_rad_s3, p.jerk_std_rad_s3());
    out.points.push_back(q);
  }
  return out;
}

Status reply_status(msg::ReplyStatus status) {
  switch (status) {
    case msg::REPLY_OK: return Status::kOk;
    case msg::REPLY_NO_ESTIMATE_YET: return Status::kNoEstimate;
    case msg::REPLY_ESTIMATE_STALE: return Status::kStale;
    case msg::REPLY_UNKNOWN_SUBJECT: return Status::kUnknownSubject;
    case msg::REPLY_BAD_REQUEST: return Status::kBadRequest;
  }
  return Status::kError;  // a status appended to the IDL after this client was built
}

}  // namespace gaitcast::client::detail
