#pragma once
// Shared by the system tests: a DDS observer (test participant, loopback-only QoS built in
// code), a launcher for the three real services, and the in-process reference computation
// with the core library (same model, same samples).
//
// Domain ids 180-209 are reserved for these tests, one per TEST (tests/integration uses
// 140-159, tests/deploy 160-179, tests/client 120-123, benchmarks 220-229). 219 is test_sensed_events_dds (both its tests, RESOURCE_LOCK). The reliability tests of issue 7 use
// 204 and 206-209 (test_crashes), 210-218 (test_sensor_faults), 230 (test_file_trust) and 231-232
// (tests/reliability/soak.py); 130 is test_overload. DDS domain ids end at 232 (Fast DDS refuses higher ones: the
// port formula overflows), so there is no room above 232.

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <gaitcastPubSubTypes.h>

#include "dds/reader.hpp"
#include "dds/request_reply.hpp"
#include "encoder_bridge/bridge_config.hpp"
#include "estimation/estimator.hpp"
#include "estimation/predictor.hpp"
#include "process.hpp"

namespace gaitcast::system_test {

using namespace std::chrono_literals;

/// Another participant of the test process (loopback-only QoS built in code, UDP).
dds::ParticipantPtr test_participant(int domain, const std::string& name = "system-test-foreign");

/// The model file made by the system_model ctest fixture.
std::string model_path();

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout);

/// Subscribes to gait_state, gait_events, service_status (and optionally joint_state) and
/// asks horizons; everything received is kept.
class Observer {
 public:
  Observer(int domain, const std::string& client_id = "system-test", bool udp_only = true);
  ~Observer();

  std::vector<msg::GaitState> states(const std::string& subject = "") const;
  std::vector<msg::GaitEvents> events(const std::string& subject = "") const;
  std::optional<msg::ServiceStatus> status(const std::string& service, const std::string& instance = "main") const;
  /// Waits until that service's latest status satisfies `condition`.
  bool wait_status(const std::string& service, const std::string& instance,
                   const std::function<bool(const msg::ServiceStatus&)>& condition, std::chrono::milliseconds timeout) const;
  /// Count of a reason in the latest status (0 when absent).
  std::uint64_t reason_count(const std::string& service, const std::string& reason, const std::string& instance = "main") const;

  std::optional<msg::HorizonReply> ask(const std::string& subject, const std::vector<double>& horizons,
                                       std::uint32_t signals = 15, std::chrono::milliseconds timeout = 2s);
  bool wait_for_prediction_service(std::chrono::milliseconds timeout);
  bool wait_for_state_writer(std::chrono::milliseconds timeout);
  bool wait_for_events_writer(std::chrono::milliseconds timeout);
  const dds::ParticipantPtr& participant() const { return participant_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  dds::ParticipantPtr participant_;
};

/// Starts the services of one test with a shared domain, model and log folder.
class Launcher {
 public:
  Launcher(int domain, const std::string& tag);
  std::unique_ptr<Process> estimator(std::vector<std::string> extra = {}, const std::string& log = "estimator");
  std::unique_ptr<Process> prediction(std::vector<std::string> extra = {}, const std::string& log = "prediction");
  std::unique_ptr<Process> bridge(std::vector<std::string> extra = {}, const std::string& log = "bridge");
  const std::string& dir() const { return dir_; }
  int domain() const { return domain_; }

 private:
  int domain_;
  std::string dir_;
  int count_ = 0;
};

/// Reference: a GaitEstimator fed the JointStates the service used (the joint_seq of every
/// non-bridged GaitState, in state order), regenerated in-process from the bridge's settings.
struct Reference {
  std::map<std::uint64_t, GaitEstimate> estimates;  ///< by GaitState seq
  std::map<std::uint64_t, Vector6> angles;          ///< angle at that state's stamp
  std::map<std::uint64_t, std::uint8_t> angle_valid;
  std::size_t skipped = 0;                           ///< bridged states (not compared)
};
/// `states` of one subject, as received (any order). Fails the test if the first state is
/// missing (the reference could not start where the service did).
Reference compute_reference(const bridge::BridgeConfig& bridge_config, std::size_t subject_index,
                            const EstimatorConfig& mhe, const std::vector<msg::GaitState>& states);

/// |a - b| <= tol * (1 + |b|).
inline bool close(double a, double b, double tol = 1e-9) { return std::abs(a - b) <= tol * (1.0 + std::abs(b)); }

}  // namespace gaitcast::system_test
