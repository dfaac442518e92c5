/* gaitcast/client.h: the C API of libgaitcast_client (over gaitcast::client::Client, see
 * client.hpp for the semantics of every status and which thread runs callbacks).
 *
 *   gaitcast_client_options o;
 *   gaitcast_client_options_init(&o, "walker");
 *   gaitcast_client* c = NULL;
 *   if (gaitcast_client_create(&o, &c) != GAITCAST_OK) { puts(gaitcast_client_last_error()); }
 *   gaitcast_events ev;
 *   if (gaitcast_client_latest_events(c, &ev) == GAITCAST_OK) use(ev.legs[0].events[GAITCAST_IC]);
 *   gaitcast_client_destroy(c);
 *
 * Plain structs, no allocation by the caller beyond them; every function returns a
 * gaitcast_status (GAITCAST_OK = 0; negative values are errors of the call itself). A struct
 * is filled also for NOT_LOCKED and STALE (the old data). Thread-safety as in client.hpp: one
 * gaitcast_client may be used from several threads; gaitcast_client_destroy must not race
 * with other calls on it. Strings are NUL-terminated and truncated to their arrays.
 */
#ifndef GAITCAST_CLIENT_H
#define GAITCAST_CLIENT_H

#include <stdint.h>

#if defined(GAITCAST_CLIENT_BUILD)
#define GAITCAST_C_API __attribute__((visibility("default")))
#else
#define GAITCAST_C_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define GAITCAST_JOINTS 6   /* hip_l, knee_l, ankle_l, hip_r, knee_r, ankle_r (eq. 27) */
#define GAITCAST_LEGS 2     /* left, right */
#define GAITCAST_EVENTS 4   /* IC, FF, HO, TO */
#define GAITCAST_MAX_HORIZONS 64
enum { GAITCAST_IC = 0, GAITCAST_FF = 1, GAITCAST_HO = 2, GAITCAST_TO = 3 };
enum { GAITCAST_SIGNAL_ANGLE = 1, GAITCAST_SIGNAL_VELOCITY = 2, GAITCAST_SIGNAL_ACCELERATION = 4, GAITCAST_SIGNAL_JERK = 8 };

typedef enum gaitcast_status {
  GAITCAST_OK = 0,
  GAITCAST_NOT_LOCKED = 1,
  GAITCAST_NO_ESTIMATE = 2,
  GAITCAST_STALE = 3,
  GAITCAST_SERVICE_ABSENT = 4,
  GAITCAST_TIMED_OUT = 5,
  GAITCAST_UNKNOWN_SUBJECT = 6,
  GAITCAST_BAD_REQUEST = 7,
  GAITCAST_CLOSED = 8,
  GAITCAST_ERROR = 9,
  GAITCAST_INVALID_ARGUMENT = -1, /* NULL pointer, bad option: see gaitcast_client_last_error() */
  GAITCAST_CREATE_FAILED = -2     /* DDS entities not created: see gaitcast_client_last_error() */
} gaitcast_status;

typedef struct gaitcast_client_options {
  char subject[33];
  int32_t domain;
  char profiles_file[256];
  char profile[64];
  int32_t shared_memory;           /* 0: UDP on 127.0.0.1 only */
  char client_id[33];              /* "": unique per client */
  int32_t request_timeout_ms;      /* default 500 */
  int32_t stale_after_ms;          /* default 250 */
  int32_t health_stale_after_ms;   /* default 3000 */
  int32_t exclusive_ownership;     /* 1: EXCLUSIVE ownership, for services run as primary and
                                      standby (dds.ownership = exclusive); default from
                                      GAITCAST_DDS_OWNERSHIP, else 0 (SHARED) */
} gaitcast_client_options;

typedef struct gaitcast_event_forecast {
  int32_t available;
  double time_to_next_s;
  double time_to_next_std_s;
  int64_t predicted_stamp_ns;
} gaitcast_event_forecast;

typedef struct gaitcast_leg_events {
  double phase;
  gaitcast_event_forecast events[GAITCAST_EVENTS];
} gaitcast_leg_events;

typedef struct gaitcast_events {
  uint64_t seq;
  int64_t stamp_ns;
  int64_t received_mono_ns;
  int64_t joint_publish_mono_ns;
  int32_t locked;
  int32_t bridging_gap;
  gaitcast_leg_events legs[GAITCAST_LEGS];
} gaitcast_events;

typedef struct gaitcast_gait_state {
  uint64_t seq;
  int64_t stamp_ns;
  int64_t received_mono_ns;
  int32_t mode;                    /* 0 waiting, 1 initializing, 2 not walking, 3 tracking */
  int32_t locked, bridging_gap, conforming;
  double v_hz, v_std_hz, s_l, s_r, s_l_std, s_r_std;
  double angle_rad[GAITCAST_JOINTS];
  int32_t angle_valid[GAITCAST_JOINTS];
  int64_t compute_ns;
  uint64_t sensed_events_used;
} gaitcast_gait_state;

typedef struct gaitcast_horizon_point {
  double horizon_s;
  int64_t target_stamp_ns;
  double angle_rad[GAITCAST_JOINTS], angle_std_rad[GAITCAST_JOINTS];
  double velocity_rad_s[GAITCAST_JOINTS], velocity_std_rad_s[GAITCAST_JOINTS];
  double acceleration_rad_s2[GAITCAST_JOINTS], acceleration_std_rad_s2[GAITCAST_JOINTS];
  double jerk_rad_s3[GAITCAST_JOINTS], jerk_std_rad_s3[GAITCAST_JOINTS];
} gaitcast_horizon_point;

typedef struct gaitcast_horizon {
  uint64_t state_seq;
  int64_t state_stamp_ns;
  int64_t estimate_age_ns;
  int64_t round_trip_ns;
  int32_t locked, bridging_gap;
  int32_t angle_valid[GAITCAST_JOINTS];
  uint32_t signal_mask;
  uint32_t count;                  /* points filled, in request order */
  gaitcast_horizon_point points[GAITCAST_MAX_HORIZONS];
  char detail[65];                 /* the service's reason when not OK */
} gaitcast_horizon;

typedef struct gaitcast_service_health {
  char service[33], instance[33], detail[129];
  int32_t health;                  /* 0 starting, 1 ok, 2 degraded, 3 failed, 4 stopping */
  int64_t received_mono_ns, uptime_ns;
  uint32_t subjects;
  uint64_t received, rejected, dropped, published;
  int64_t latency_p50_ns, latency_p99_ns;
} gaitcast_service_health;

typedef struct gaitcast_client gaitcast_client;

/* Runs on the client's event thread / request thread (client.hpp); `user` is passed back. */
typedef void (*gaitcast_events_callback)(const gaitcast_events* events, void* user);
typedef void (*gaitcast_horizon_callback)(gaitcast_status status, const gaitcast_horizon* horizon, void* user);

/* Defaults, the subject copied in, domain/profile/transports from GAITCAST_DDS_DOMAIN,
 * GAITCAST_DDS_PROFILE and GAITCAST_DDS_TRANSPORTS when set. */
GAITCAST_C_API gaitcast_status gaitcast_client_options_init(gaitcast_client_options* options, const char* subject);
GAITCAST_C_API gaitcast_status gaitcast_client_create(const gaitcast_client_options* options, gaitcast_client** out);
GAITCAST_C_API void gaitcast_client_destroy(gaitcast_client* client);
/* The reason of the calling thread's last INVALID_ARGUMENT / CREATE_FAILED. */
GAITCAST_C_API const char* gaitcast_client_last_error(void);
GAITCAST_C_API const char* gaitcast_status_name(gaitcast_status status);

/* OK once the prediction service is discovered, else SERVICE_ABSENT after timeout_ms. */
GAITCAST_C_API gaitcast_status gaitcast_client_wait_for_service(gaitcast_client* client, int32_t timeout_ms);
GAITCAST_C_API gaitcast_status gaitcast_client_latest_events(gaitcast_client* client, gaitcast_events* out);
/* NULL callback removes it. */
GAITCAST_C_API gaitcast_status gaitcast_client_on_events(gaitcast_client* client, gaitcast_events_callback callback,
                                                         void* user);
GAITCAST_C_API gaitcast_status gaitcast_client_gait_state(gaitcast_client* client, gaitcast_gait_state* out);
/* timeout_ms < 0: the client's request_timeout_ms. `out` is always filled (count 0 unless OK). */
GAITCAST_C_API gaitcast_status gaitcast_client_horizon(gaitcast_client* client, const double* horizons_s,
                                                       uint32_t count, uint32_t signals, int32_t timeout_ms,
                                                       gaitcast_horizon* out);
GAITCAST_C_API gaitcast_status gaitcast_client_horizon_async(gaitcast_client* client, const double* horizons_s,
                                                             uint32_t count, uint32_t signals, int32_t timeout_ms,
                                                             gaitcast_horizon_callback done, void* user);
/* service: "encoder-bridge", "estimator" or "prediction"; instance NULL = "main". */
GAITCAST_C_API gaitcast_status gaitcast_client_service_health(gaitcast_client* client, const char* service,
                                                              const char* instance, gaitcast_service_health* out);

#ifdef __cplusplus
}
#endif

#endif /* GAITCAST_CLIENT_H */
