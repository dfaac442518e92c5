// The C API (gaitcast/client.h) over gaitcast::client::Client: plain structs in, status codes
// out; no exception crosses it.
#include "gaitcast/client.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "gaitcast/client.hpp"

namespace gc = gaitcast::client;

struct gaitcast_client {
  explicit gaitcast_client(const gc::Options& o) : client(o) {}
  gc::Client client;
};

static_assert(static_cast<int>(gc::Status::kOk) == GAITCAST_OK && static_cast<int>(gc::Status::kError) == GAITCAST_ERROR,
              "gaitcast_status mirrors gaitcast::client::Status in order");

namespace {

thread_local std::string last_error;

gaitcast_status invalid(const std::string& why) {
  last_error = why;
  return GAITCAST_INVALID_ARGUMENT;
}

gaitcast_status code(gc::Status s) { return static_cast<gaitcast_status>(static_cast<int>(s)); }

template <std::size_t N>
void copy_string(char (&dst)[N], const std::string& src) {
  const std::size_t n = std::min(src.size(), N - 1);
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

template <class Dst, class Src>
void copy_array(Dst& dst, const Src& src) {
  for (std::size_t i = 0; i < src.size(); ++i) dst[i] = src[i];
}

void fill(gaitcast_events* out, const gc::Events& e) {
  *out = gaitcast_events{};
  out->seq = e.seq;
  out->stamp_ns = e.stamp_ns;
  out->received_mono_ns = e.received_mono_ns;
  out->joint_publish_mono_ns = e.joint_publish_mono_ns;
  out->locked = e.locked;
  out->bridging_gap = e.bridging_gap;
  for (int leg = 0; leg < GAITCAST_LEGS; ++leg) {
    out->legs[leg].phase = e.legs[static_cast<std::size_t>(leg)].phase;
    for (int k = 0; k < GAITCAST_EVENTS; ++k) {
      const auto& f = e.legs[static_cast<std::size_t>(leg)].events[static_cast<std::size_t>(k)];
      out->legs[leg].events[k] = {f.available, f.time_to_next_s, f.time_to_next_std_s, f.predicted_stamp_ns};
    }
  }
}

void fill(gaitcast_horizon* out, const gc::Result<gc::Horizon>& r) {
  std::memset(out, 0, sizeof(*out));
  const gc::Horizon& h = r.value;
  out->state_seq = h.state_seq;
  out->state_stamp_ns = h.state_stamp_ns;
  out->estimate_age_ns = h.estimate_age_ns;
  out->round_trip_ns = h.round_trip_ns;
  out->locked = h.locked;
  out->bridging_gap = h.bridging_gap;
  copy_array(out->angle_valid, h.angle_valid);
  out->signal_mask = h.signal_mask;
  out->count = static_cast<std::uint32_t>(std::min<std::size_t>(h.points.size(), GAITCAST_MAX_HORIZONS));
  for (std::uint32_t i = 0; i < out->count; ++i) {
    const gc::HorizonPoint& p = h.points[i];
    gaitcast_horizon_point& q = out->points[i];
    q.horizon_s = p.horizon_s;
    q.target_stamp_ns = p.target_stamp_ns;
    copy_array(q.angle_rad, p.angle_rad);
    copy_array(q.angle_std_rad, p.angle_std_rad);
    copy_array(q.velocity_rad_s, p.velocity_rad_s);
    copy_array(q.velocity_std_rad_s, p.velocity_std_rad_s);
    copy_array(q.acceleration_rad_s2, p.acceleration_rad_s2);
    copy_array(q.acceleration_std_rad_s2, p.acceleration_std_rad_s2);
    copy_array(q.jerk_rad_s3, p.jerk_rad_s3);
    copy_array(q.jerk_std_rad_s3, p.jerk_std_rad_s3);
  }
  copy_string(out->detail, r.detail);
}

std::chrono::milliseconds ms(int32_t v) { return std::chrono::milliseconds(v); }

}  // namespace

extern "C" {

gaitcast_status gaitcast_client_options_init(gaitcast_client_options* options, const char* subject) {
  if (options == nullptr || subject == nullptr) return invalid("options and subject must not be NULL");
  *options = gaitcast_client_options{};
  try {
    const gc::Options o = gc::Options::from_environment(subject);
    copy_string(options->subject, o.subject);
    options->domain = o.domain;
    copy_string(options->profile, o.profile);
    options->shared_memory = o.shared_memory;
    options->request_timeout_ms = static_cast<int32_t>(o.request_timeout.count());
    options->stale_after_ms = static_cast<int32_t>(o.stale_after.count());
    options->health_stale_after_ms = static_cast<int32_t>(o.health_stale_after.count());
    options->exclusive_ownership = o.exclusive_ownership ? 1 : 0;
  } catch (const std::exception& e) {
    return invalid(e.what());
  }
  if (std::strlen(subject) >= sizeof(options->subject)) return invalid("subject longer than 32 characters");
  return GAITCAST_OK;
}

gaitcast_status gaitcast_client_create(const gaitcast_client_options* options, gaitcast_client** out) {
  if (options == nullptr || out == nullptr) return invalid("options and out must not be NULL");
  *out = nullptr;
  gc::Options o;
  // Arrays may come unterminated from other languages: read at most their size.
  o.subject.assign(options->subject, strnlen(options->subject, sizeof(options->subject)));
  o.domain = options->domain;
  o.profiles_file.assign(options->profiles_file, strnlen(options->profiles_file, sizeof(options->profiles_file)));
  o.profile.assign(options->profile, strnlen(options->profile, sizeof(options->profile)));
  o.shared_memory = options->shared_memory != 0;
  o.client_id.assign(options->client_id, strnlen(options->client_id, sizeof(options->client_id)));
  o.request_timeout = ms(options->request_timeout_ms);
  o.stale_after = ms(options->stale_after_ms);
  o.health_stale_after = ms(options->health_stale_after_ms);
  o.exclusive_ownership = options->exclusive_ownership != 0;
  try {
    *out = new gaitcast_client(o);
  } catch (const std::exception& e) {
    last_error = e.what();
    return GAITCAST_CREATE_FAILED;
  }
  return GAITCAST_OK;
}

void gaitcast_client_destroy(gaitcast_client* client) { delete client; }

const char* gaitcast_client_last_error(void) { return last_error.c_str(); }

const char* gaitcast_status_name(gaitcast_status status) {
  if (status == GAITCAST_INVALID_ARGUMENT) return "invalid argument";
  if (status == GAITCAST_CREATE_FAILED) return "create failed";
  if (status < GAITCAST_OK || status > GAITCAST_ERROR) return "?";
  return gc::to_string(static_cast<gc::Status>(status));
}

gaitcast_status gaitcast_client_wait_for_service(gaitcast_client* client, int32_t timeout_ms) {
  if (client == nullptr || timeout_ms < 0) return invalid("client must not be NULL, timeout_ms >= 0");
  return client->client.wait_for_service(ms(timeout_ms)) ? GAITCAST_OK : GAITCAST_SERVICE_ABSENT;
}

gaitcast_status gaitcast_client_latest_events(gaitcast_client* client, gaitcast_events* out) {
  if (client == nullptr || out == nullptr) return invalid("client and out must not be NULL");
  const auto r = client->client.latest_events();
  fill(out, r.value);
  return code(r.status);
}

gaitcast_status gaitcast_client_on_events(gaitcast_client* client, gaitcast_events_callback callback, void* user) {
  if (client == nullptr) return invalid("client must not be NULL");
  if (callback == nullptr) {
    client->client.on_events({});
  } else {
    client->client.on_events([callback, user](const gc::Events& e) {
      gaitcast_events c;
      fill(&c, e);
      callback(&c, user);
    });
  }
  return GAITCAST_OK;
}

gaitcast_status gaitcast_client_gait_state(gaitcast_client* client, gaitcast_gait_state* out) {
  if (client == nullptr || out == nullptr) return invalid("client and out must not be NULL");
  const auto r = client->client.gait_state();
  const gc::GaitState& s = r.value;
  *out = gaitcast_gait_state{};
  out->seq = s.seq;
  out->stamp_ns = s.stamp_ns;
  out->received_mono_ns = s.received_mono_ns;
  out->mode = static_cast<int32_t>(s.mode);
  out->locked = s.locked;
  out->bridging_gap = s.bridging_gap;
  out->conforming = s.conforming;
  out->v_hz = s.v_hz;
  out->v_std_hz = s.v_std_hz;
  out->s_l = s.s_l;
  out->s_r = s.s_r;
  out->s_l_std = s.s_l_std;
  out->s_r_std = s.s_r_std;
  copy_array(out->angle_rad, s.angle_rad);
  copy_array(out->angle_valid, s.angle_valid);
  out->compute_ns = s.compute_ns;
  out->sensed_events_used = s.sensed_events_used;
  return code(r.status);
}

gaitcast_status gaitcast_client_horizon(gaitcast_client* client, const double* horizons_s, uint32_t count,
                                        uint32_t signals, int32_t timeout_ms, gaitcast_horizon* out) {
  if (client == nullptr || out == nullptr || (horizons_s == nullptr && count > 0)) {
    return invalid("client, out and horizons_s must not be NULL");
  }
  const auto r = client->client.horizon(std::vector<double>(horizons_s, horizons_s + count), signals, ms(timeout_ms));
  fill(out, r);
  return code(r.status);
}

gaitcast_status gaitcast_client_horizon_async(gaitcast_client* client, const double* horizons_s, uint32_t count,
                                              uint32_t signals, int32_t timeout_ms, gaitcast_horizon_callback done,
                                              void* user) {
  if (client == nullptr || done == nullptr || (horizons_s == nullptr && count > 0)) {
    return invalid("client, done and horizons_s must not be NULL");
  }
  client->client.horizon_async(
      std::vector<double>(horizons_s, horizons_s + count),
      [done, user](const gc::Result<gc::Horizon>& r) {
        gaitcast_horizon h;  // ~25 kB: on the request thread's stack, once per completion
        fill(&h, r);
        done(code(r.status), &h, user);
      },
      signals, ms(timeout_ms));
  return GAITCAST_OK;
}

gaitcast_status gaitcast_client_service_health(gaitcast_client* client, const char* service, const char* instance,
                                               gaitcast_service_health* out) {
  if (client == nullptr || service == nullptr || out == nullptr) return invalid("client, service and out must not be NULL");
  const auto r = client->client.service_health(service, instance != nullptr ? instance : "main");
  const gc::ServiceHealth& h = r.value;
  *out = gaitcast_service_health{};
  copy_string(out->service, h.service);
  copy_string(out->instance, h.instance);
  copy_string(out->detail, h.detail);
  out->health = static_cast<int32_t>(h.health);
  out->received_mono_ns = h.received_mono_ns;
  out->uptime_ns = h.uptime_ns;
  out->subjects = h.subjects;
  out->received = h.received;
  out->rejected = h.rejected;
  out->dropped = h.dropped;
  out->published = h.published;
  out->latency_p50_ns = h.latency_p50_ns;
  out->latency_p99_ns = h.latency_p99_ns;
  return code(r.status);
}

}  // extern "C"
