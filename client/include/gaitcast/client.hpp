#pragma once
/// @file client.hpp
/// @brief gaitcast::client::Client: one subject's gait events, gait state, horizon predictions
/// and the services' health, without any DDS type in sight.
///
///   gaitcast::client::Options options;
///   options.subject = "walker";
///   gaitcast::client::Client client(options);          // throws ClientError on bad options
///   client.wait_for_service(std::chrono::seconds(5));
///   auto events = client.latest_events();               // poll, never blocks
///   if (events.ok()) use(events.value.legs[0].events[gaitcast::client::kIC].time_to_next_s);
///   auto h = client.horizon({0.1, 0.2});                // blocks at most options.request_timeout
///
/// Every query returns a Result whose `status` says what happened: no estimate yet, stale,
/// service absent, timed out, ... (Status below). Exceptions are thrown only by the
/// constructor (bad options, DDS entities that cannot be created).
///
/// Threads. All member functions may be called from any thread at the same time. Callbacks
/// run on threads the Client owns, never on a DDS thread and never on the caller's:
///  - on_events callbacks on the client's event thread, one call at a time, with the newest
///    events (samples that arrive while a callback runs are coalesced into the next call and
///    counted in Counters::events_coalesced);
///  - horizon_async completions on the client's request thread, one at a time, in the order
///    the requests were made, each exactly once (also on timeout and when the Client is
///    destroyed: status kTimedOut / kClosed).
/// A callback may call any member, except on_events from an events callback (it waits for that
/// very callback) and the destructor from either. The destructor waits for a running callback
/// and for the reply (or the timeout) of an async request already being waited on; requests
/// still queued behind it complete with kClosed.
///
/// DDS: the participant uses the project's loopback-only QoS unless `profile` names a profile
/// of the XML profiles file (docs/deployment.md); the events and state readers are
/// content-filtered on the subject, the horizon replies on this client's id.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(GAITCAST_CLIENT_BUILD)
#define GAITCAST_CLIENT_API __attribute__((visibility("default")))
#else
#define GAITCAST_CLIENT_API
#endif

namespace gaitcast::client {

/// Joint channels in the order of the measurement vector z (paper eq. 27).
enum Joint { kHipL, kKneeL, kAnkleL, kHipR, kKneeR, kAnkleR, kJointCount };
/// Legs and events (paper Fig. 1).
enum Leg { kLeft, kRight, kLegCount };
enum Event { kIC, kFF, kHO, kTO, kEventCount };
/// Signals of a horizon request (bit mask).
enum Signal : unsigned { kAngle = 1, kVelocity = 2, kAcceleration = 4, kJerk = 8 };

enum class Status {
  kOk,             ///< fresh data from a locked (or gap-bridging) estimate
  kNotLocked,      ///< fresh data, but the estimator is not locked on: do not act on it
  kNoEstimate,     ///< nothing received for this subject yet (or the service has no estimate)
  kStale,          ///< the newest data is older than Options::stale_after (or the service says so)
  kServiceAbsent,  ///< the service that provides it is not discovered on the domain
  kTimedOut,       ///< a horizon request got no reply within its timeout
  kUnknownSubject, ///< the prediction service does not know the subject
  kBadRequest,     ///< the service refused the request (Result::detail says why)
  kClosed,         ///< the Client is being destroyed (pending async requests)
  kError,          ///< the request could not be written (Result::detail says why)
};
GAITCAST_CLIENT_API const char* to_string(Status status);

template <class T>
struct Result {
  Status status = Status::kNoEstimate;
  T value{};              ///< meaningful for kOk and kNotLocked (and kStale: the old data)
  std::string detail;     ///< a human-readable reason when not kOk
  bool ok() const { return status == Status::kOk; }
};

/// Times: *_stamp_ns are on the data source's monotonic clock (the encoder's host);
/// received_mono_ns is this host's CLOCK_MONOTONIC when the sample arrived.
struct EventForecast {
  bool available = false;         ///< false: the gait model lacks this event
  double time_to_next_s = 0;      ///< from Events::stamp_ns to the next occurrence (eq. 36)
  double time_to_next_std_s = 0;
  std::int64_t predicted_stamp_ns = 0;
};
struct LegEvents {
  double phase = 0;               ///< this leg's phase from its (sensed) IC, mod 1, [0, 1): s without a foot sensor
  std::array<EventForecast, kEventCount> events{};
};
struct Events {
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  std::int64_t received_mono_ns = 0;
  std::int64_t joint_publish_mono_ns = 0;  ///< same host as the bridge: latency = received - this
  bool locked = false;
  bool bridging_gap = false;      ///< predicted through a sensor gap (larger std)
  std::array<LegEvents, kLegCount> legs{};
};

enum class EstimatorMode { kWaitingForData, kInitializing, kNotWalking, kTracking };
struct GaitState {
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  std::int64_t received_mono_ns = 0;
  EstimatorMode mode = EstimatorMode::kWaitingForData;
  bool locked = false, bridging_gap = false, conforming = false;
  double v_hz = 0, v_std_hz = 0;  ///< stride frequency v = 1/T (eq. 16)
  double s_l = 0, s_r = 0;        ///< normalized times (phases, unwrapped), cycles
  double s_l_std = 0, s_r_std = 0;
  std::array<double, kJointCount> angle_rad{};
  std::array<bool, kJointCount> angle_valid{};
  std::int64_t compute_ns = 0;
  std::uint64_t sensed_events_used = 0;
};

struct HorizonPoint {
  double horizon_s = 0;
  std::int64_t target_stamp_ns = 0;
  std::array<double, kJointCount> angle_rad{}, angle_std_rad{};
  std::array<double, kJointCount> velocity_rad_s{}, velocity_std_rad_s{};
  std::array<double, kJointCount> acceleration_rad_s2{}, acceleration_std_rad_s2{};
  std::array<double, kJointCount> jerk_rad_s3{}, jerk_std_rad_s3{};
};
struct Horizon {
  std::uint64_t state_seq = 0;
  std::int64_t state_stamp_ns = 0;
  std::int64_t estimate_age_ns = 0;
  std::int64_t round_trip_ns = 0;
  bool locked = false, bridging_gap = false;
  std::array<bool, kJointCount> angle_valid{};
  unsigned signal_mask = 0;
  std::vector<HorizonPoint> points;  ///< in request order
};

enum class Health { kStarting, kOk, kDegraded, kFailed, kStopping };
struct ServiceHealth {
  std::string service, instance, detail;
  Health health = Health::kStarting;
  std::int64_t received_mono_ns = 0;
  std::int64_t uptime_ns = 0;
  std::uint32_t subjects = 0;
  std::uint64_t received = 0, rejected = 0, dropped = 0, published = 0;
  std::int64_t latency_p50_ns = 0, latency_p99_ns = 0;
};

struct Options {
  std::string subject;               ///< required: 1..32 of [A-Za-z0-9_.-]
  int domain = 0;                    ///< DDS domain id, 0..232
  std::string profiles_file;         ///< Fast DDS XML; empty: $FASTRTPS_DEFAULT_PROFILES_FILE
  std::string profile;               ///< participant profile in it; empty: loopback-only QoS
  bool shared_memory = false;        ///< loopback QoS: UDP on 127.0.0.1 plus shared memory
  std::string client_id;             ///< reply filter id; empty: unique per Client
  std::chrono::milliseconds request_timeout{500};   ///< default horizon timeout
  std::chrono::milliseconds stale_after{250};       ///< events/state older than this: kStale (G50)
  std::chrono::milliseconds health_stale_after{3000};  ///< status is ~1 Hz
  /// Read events, states and replies with EXCLUSIVE ownership: required when the services run
  /// as primary and standby (dds.ownership = exclusive, docs/deployment.md); false: SHARED.
  bool exclusive_ownership = false;
  /// Options with domain, profile, transports and ownership from GAITCAST_DDS_DOMAIN,
  /// GAITCAST_DDS_PROFILE, GAITCAST_DDS_TRANSPORTS (udp+shm) and GAITCAST_DDS_OWNERSHIP
  /// (exclusive), like the services.
  GAITCAST_CLIENT_API static Options from_environment(const std::string& subject);
};

struct Counters {
  std::uint64_t events = 0, states = 0, statuses = 0;
  std::uint64_t events_coalesced = 0;  ///< arrived while the callback ran; only the newest got it
  std::uint64_t requests = 0, replies = 0, timeouts = 0, orphan_replies = 0, send_failed = 0;
  std::uint64_t callback_errors = 0;   ///< exceptions thrown by user callbacks (caught)
};

class GAITCAST_CLIENT_API ClientError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GAITCAST_CLIENT_API Client {
 public:
  using EventsCallback = std::function<void(const Events&)>;
  using HorizonCallback = std::function<void(const Result<Horizon>&)>;

  /// Throws ClientError for bad options or when the DDS entities cannot be created.
  explicit Client(const Options& options);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  /// True once the prediction service (events writer and horizon replier) is discovered.
  bool wait_for_service(std::chrono::milliseconds timeout) const;

  /// The newest events of the subject. Never blocks.
  Result<Events> latest_events() const;
  /// Called with each new events sample (coalesced, see the file comment); an empty function
  /// removes the callback.
  void on_events(EventsCallback callback);

  /// The newest estimator state of the subject. Never blocks.
  Result<GaitState> gait_state() const;

  /// Predictions `horizons_s` seconds after the latest estimate (0..64 values >= 0). Blocks
  /// at most `timeout` (default Options::request_timeout); kServiceAbsent without sending when
  /// no prediction service is discovered.
  Result<Horizon> horizon(const std::vector<double>& horizons_s, unsigned signals = kAngle | kVelocity,
                          std::chrono::milliseconds timeout = std::chrono::milliseconds(-1));
  /// The same without blocking: `done` runs once on the request thread.
  void horizon_async(const std::vector<double>& horizons_s, HorizonCallback done, unsigned signals = kAngle | kVelocity,
                     std::chrono::milliseconds timeout = std::chrono::milliseconds(-1));

  /// The latest status of one service ("encoder-bridge", "estimator", "prediction"):
  /// kServiceAbsent if never heard of, kStale if older than Options::health_stale_after.
  Result<ServiceHealth> service_health(const std::string& service, const std::string& instance = "main") const;
  /// Every service instance heard of so far.
  std::vector<ServiceHealth> services() const;

  const std::string& subject() const;
  const std::string& client_id() const;
  Counters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gaitcast::client
