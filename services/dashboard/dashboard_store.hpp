#pragma once
/// @file dashboard_store.hpp
/// @brief The dashboard's latest view of every subject and service, filled from DDS samples
/// and turned into JSON (docs/deployment.md, "Live view"). Thread-safe: the add_* calls come
/// from Fast DDS threads and only copy under a mutex; the JSON (with the predictions) is
/// built on the caller's thread from a copy.

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <gaitcast.h>
#include <nlohmann/json.hpp>

#include "svc/model_file.hpp"
#include "estimation/predictor.hpp"

namespace gaitcast::dashboard {

struct StoreLimits {
  std::size_t max_subjects = 64;
  std::int64_t subject_timeout_ns = 10'000'000'000;
};

class DashboardStore {
 public:
  DashboardStore(svc::LoadedModel model, const PredictorConfig& predictor, StoreLimits limits);

  // Each takes the sample and its receipt time (CLOCK_MONOTONIC ns). Samples of a subject
  // beyond max_subjects are counted in rejected_subjects(), not stored.
  void add(msg::GaitState&& s, std::int64_t now_ns);
  void add(const msg::GaitEvents& e, std::int64_t now_ns);
  void add(const msg::SensedGaitEvent& e, std::int64_t now_ns);
  void add(msg::ServiceStatus&& s, std::int64_t now_ns);

  /// {"subjects":[ids], "count":n, "rejected_subjects":k}, after forgetting silent subjects.
  nlohmann::json subjects(std::int64_t now_ns);
  /// One subject's panel data; null when the subject is unknown.
  nlohmann::json subject(const std::string& id, std::int64_t now_ns);
  /// Every subject's panel and every service's health: one /events frame.
  nlohmann::json everything(std::int64_t now_ns);
  nlohmann::json services(std::int64_t now_ns);

  std::uint64_t rejected_subjects() const;

 private:
  struct AngleSample {
    std::int64_t stamp_ns = 0;
    double angle_rad[6] = {};
    std::uint8_t valid = 0;
  };
  struct Sensed {
    std::int64_t stamp_ns = 0;
    std::int64_t receipt_ns = 0;
    int leg = 0, event = 0;
    double confidence = 0.0;
    std::string source;
  };
  /// What a panel shows of a GaitEvents, as plain values: copying a msg::GaitEvents
  /// default-constructs its nested structs, each registering every type with Fast DDS (G54).
  struct EventsView {
    struct Countdown {
      bool available = false;
      double time_to_next_s = 0.0, std_s = 0.0;
    };
    struct Leg {
      double phase = 0.0;
      Countdown events[4];
    };
    bool locked = false;
    Leg legs[2];
  };
  struct Slot {
    std::optional<msg::GaitState> state;  // optional: fastddsgen default constructors are slow
    std::int64_t state_receipt_ns = 0;
    std::optional<EventsView> events;
    std::int64_t events_receipt_ns = 0;
    std::deque<AngleSample> angles;  // the last ~1.5 s of measured angles (from the GaitStates)
    std::deque<Sensed> sensed;       // the last few foot-sensor events
    std::int64_t last_receipt_ns = 0;
    std::uint64_t states = 0, event_samples = 0, sensed_total = 0;
  };
  struct Service {
    std::unique_ptr<msg::ServiceStatus> status;
    std::int64_t receipt_ns = 0;
  };

  Slot* slot(const std::string& id, std::int64_t now_ns);  // caller holds mutex_
  static void add_angles(Slot& sl, const msg::GaitState& s);  // caller holds mutex_
  void expire(std::int64_t now_ns);                       // caller holds mutex_
  nlohmann::json panel(const std::string& id, const Slot& copy, std::int64_t now_ns) const;

  svc::LoadedModel model_;
  Predictor predictor_;
  StoreLimits limits_;
  mutable std::mutex mutex_;
  std::map<std::string, Slot> subjects_;
  std::map<std::string, Service> services_;
  std::uint64_t rejected_subjects_ = 0;
};

}  // namespace gaitcast::dashboard
