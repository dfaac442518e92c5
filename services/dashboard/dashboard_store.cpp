#include "dashboard/dashboard_store.hpp"

#include <array>
#include <cmath>

#include "svc/conversions.hpp"
#include "svc/status_publisher.hpp"
#include "vocabulary/gait_types.hpp"

namespace gaitcast::dashboard {

namespace {
using nlohmann::json;
constexpr std::int64_t kKeepAnglesNs = 1'500'000'000;  // measured angles kept per subject
constexpr std::int64_t kAngleStepNs = 20'000'000;      // measured angles sent at 50 Hz at most
constexpr std::size_t kKeepSensed = 8;
constexpr double kPlotSpanS = 1.0;   // the panels show the last and the next second
constexpr double kPlotStepS = 0.05;  // predicted points every 50 ms
constexpr double kRadToDeg = 57.29577951308232;
const char* const kEventNames[] = {"IC", "FF", "HO", "TO"};

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }
double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }
// Plotted values at the panel's resolution, 0.01 deg and 1 ms (G54): the shortest decimal form
// of such a number has a few digits instead of 17.
double deg(double rad) { return std::round(finite_or_zero(rad) * kRadToDeg * 100.0) / 100.0; }
double plot_s(double s) { return std::round(s * 1000.0) / 1000.0; }

const char* mode_name(msg::EstimatorMode m) {
  switch (m) {
    case msg::ESTIMATOR_WAITING_FOR_DATA: return "waiting_for_data";
    case msg::ESTIMATOR_INITIALIZING: return "initializing";
    case msg::ESTIMATOR_NOT_WALKING: return "not_walking";
    case msg::ESTIMATOR_TRACKING: return "tracking";
  }
  return "unknown";
}
}  // namespace

DashboardStore::DashboardStore(svc::LoadedModel model, const PredictorConfig& predictor, StoreLimits limits)
    : model_(std::move(model)), predictor_(*model_.model, predictor), limits_(limits) {}

DashboardStore::Slot* DashboardStore::slot(const std::string& id, std::int64_t now_ns) {
  auto it = subjects_.find(id);
  if (it == subjects_.end()) {
    if (subjects_.size() >= limits_.max_subjects) {
      ++rejected_subjects_;
      return nullptr;
    }
    it = subjects_.emplace(id, Slot{}).first;
  }
  it->second.last_receipt_ns = now_ns;
  return &it->second;
}

void DashboardStore::add(msg::GaitState&& s, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  Slot* sl = slot(s.subject_id().to_string(), now_ns);
  if (sl == nullptr) return;
  add_angles(*sl, s);
  sl->state = std::move(s);  // assigns into the held one after the first
  sl->state_receipt_ns = now_ns;
  ++sl->states;
}

void DashboardStore::add(const msg::GaitEvents& e, std::int64_t now_ns) {
  EventsView v;
  v.locked = e.locked();
  for (int leg = 0; leg < kLegs; ++leg) {
    const msg::LegEvents& le = e.legs()[leg];
    v.legs[leg].phase = le.phase();
    for (int k = 0; k < kEvents; ++k) {
      const msg::EventPrediction& ep = le.events()[k];
      v.legs[leg].events[k] = {ep.available(), ep.time_to_next_s(), ep.time_to_next_std_s()};
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  Slot* sl = slot(e.subject_id().to_string(), now_ns);
  if (sl == nullptr) return;
  sl->events = v;
  sl->events_receipt_ns = now_ns;
  ++sl->event_samples;
}

// The measured angles are the ones each GaitState carries (the JointState the estimator used),
// so the dashboard needs no joint_state reader and the bridge sends each sample to the estimator
// only (G53). While bridging a gap they are predicted, not measured: not drawn.
void DashboardStore::add_angles(Slot& sl, const msg::GaitState& s) {
  if (s.bridging_gap()) return;
  AngleSample a;
  a.stamp_ns = s.stamp_ns();
  for (int c = 0; c < 6; ++c) {
    a.angle_rad[c] = s.angle_rad()[c];
    if (s.angle_valid()[c] && std::isfinite(a.angle_rad[c])) a.valid |= static_cast<std::uint8_t>(1u << c);
  }
  if (!sl.angles.empty() && a.stamp_ns <= sl.angles.back().stamp_ns) {
    // Far back: a restarted source (another clock), its old history is dropped. Slightly
    // back: a late or duplicate sample (best effort), not plotted.
    if (a.stamp_ns > sl.angles.back().stamp_ns - kKeepAnglesNs) return;
    sl.angles.clear();
  }
  sl.angles.push_back(a);
  while (sl.angles.front().stamp_ns < a.stamp_ns - kKeepAnglesNs) sl.angles.pop_front();
}

void DashboardStore::add(const msg::SensedGaitEvent& e, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  Slot* sl = slot(e.subject_id().to_string(), now_ns);
  if (sl == nullptr) return;
  sl->sensed.push_back(Sensed{e.stamp_ns(), now_ns, static_cast<int>(e.leg()), static_cast<int>(e.event()),
                              e.confidence(), e.source_id().to_string()});
  while (sl->sensed.size() > kKeepSensed) sl->sensed.pop_front();
  ++sl->sensed_total;
}

void DashboardStore::add(msg::ServiceStatus&& s, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string key = s.service().to_string() + "/" + s.instance().to_string();
  Service& sv = services_[key];
  sv.status = std::make_unique<msg::ServiceStatus>(std::move(s));
  sv.receipt_ns = now_ns;
}

void DashboardStore::expire(std::int64_t now_ns) {
  for (auto it = subjects_.begin(); it != subjects_.end();) {
    it = now_ns - it->second.last_receipt_ns > limits_.subject_timeout_ns ? subjects_.erase(it) : std::next(it);
  }
}

std::uint64_t DashboardStore::rejected_subjects() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rejected_subjects_;
}

json DashboardStore::subjects(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  expire(now_ns);
  json ids = json::array();
  for (const auto& [id, s] : subjects_) ids.push_back(id);
  return {{"subjects", ids}, {"count", subjects_.size()}, {"rejected_subjects", rejected_subjects_}};
}

json DashboardStore::subject(const std::string& id, std::int64_t now_ns) {
  Slot copy;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    expire(now_ns);
    auto it = subjects_.find(id);
    if (it == subjects_.end()) return nullptr;
    copy = it->second;
  }
  return panel(id, copy, now_ns);
}

json DashboardStore::services(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  json out = json::array();
  for (const auto& [key, sv] : services_) {
    const msg::ServiceStatus& s = *sv.status;
    out.push_back({{"service", s.service().to_string()},
                   {"instance", s.instance().to_string()},
                   {"health", svc::health_name(s.health())},
                   {"detail", s.detail().to_string()},
                   {"subjects", s.subjects()},
                   {"received", s.received()},
                   {"rejected", s.rejected()},
                   {"dropped", s.dropped()},
                   {"latency_p50_ms", static_cast<double>(s.latency_p50_ns()) * 1e-6},
                   {"latency_p99_ms", static_cast<double>(s.latency_p99_ns()) * 1e-6},
                   {"age_s", seconds(now_ns - sv.receipt_ns)}});
  }
  return out;
}

json DashboardStore::everything(std::int64_t now_ns) {
  std::map<std::string, Slot> copies;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    expire(now_ns);
    for (const auto& [id, s] : subjects_) copies.emplace(id, s);
  }
  json panels = json::array();
  for (const auto& [id, s] : copies) panels.push_back(panel(id, s, now_ns));
  return {{"now_s", seconds(now_ns)}, {"subjects", panels}, {"services", services(now_ns)}};
}

json DashboardStore::panel(const std::string& id, const Slot& s, std::int64_t now_ns) const {
  json p = {{"id", id},
            {"counts", {{"gait_state", s.states}, {"gait_events", s.event_samples},
                        {"sensed_events", s.sensed_total}}},
            {"age_s", {{"gait_state", s.state ? seconds(now_ns - s.state_receipt_ns) : -1.0},
                       {"gait_events", s.events ? seconds(now_ns - s.events_receipt_ns) : -1.0}}}};
  json names = json::array();
  for (int c = 0; c < kChannels; ++c) names.push_back(channel_name(c));
  p["channels"] = names;

  std::int64_t ref_ns = s.angles.empty() ? 0 : s.angles.back().stamp_ns;  // plot time 0
  json predicted = nullptr;
  if (s.state) {
    const msg::GaitState& g = *s.state;
    ref_ns = g.stamp_ns();
    p["state"] = {{"seq", g.seq()}, {"mode", mode_name(g.mode())}, {"locked", g.locked()},
                  {"bridging_gap", g.bridging_gap()}, {"conforming", g.conforming()},
                  {"nis_window_per_dof", finite_or_zero(g.nis_window_per_dof())},
                  {"variance_scale", finite_or_zero(g.variance_scale())}, {"diverged", g.diverged()},
                  {"v_hz", finite_or_zero(g.v_hz())}, {"sensed_events_used", g.sensed_events_used()},
                  {"phase_std", {finite_or_zero(g.s_l_std()), finite_or_zero(g.s_r_std())}},
                  {"model_match", g.model_id().to_string() == model_.id}};
    GaitEstimate est;
    Vector6 angle_rad;
    std::uint8_t angle_valid = 0;
    if (g.model_id().to_string() == model_.id && svc::usable(g) &&
        !svc::from_msg(g, model_.model->modes(), est, angle_rad, angle_valid)) {
      // The current estimate's trajectory (eq. 32-34) back over the last second, where it can be
      // held against the measured angles, and forward over the next: G52.
      json t = json::array(), mean = json::array(), sd = json::array();
      for (int c = 0; c < kChannels; ++c) {
        mean.push_back(json::array());
        sd.push_back(json::array());
      }
      std::array<SignalPrediction, kChannels> hp;
      const int steps = static_cast<int>(std::lround(kPlotSpanS / kPlotStepS));
      for (int k = -steps; k <= steps; ++k) {
        const double h = k * kPlotStepS;
        predictor_.predict_angles(est, angle_rad, h, hp);  // the angles alone (G54)
        t.push_back(plot_s(h));
        for (int c = 0; c < kChannels; ++c) {
          const bool ok = (angle_valid >> c) & 1u;
          mean[c].push_back(ok ? deg(hp[c].value) : 0.0);
          sd[c].push_back(ok ? deg(hp[c].std) : 0.0);
        }
      }
      predicted = {{"t_s", t}, {"deg", mean}, {"std_deg", sd}};
    }
  }
  p["predicted"] = predicted;

  json mt = json::array(), md = json::array();
  for (int c = 0; c < kChannels; ++c) md.push_back(json::array());
  bool first = true;
  std::int64_t last_ns = 0;
  for (const AngleSample& a : s.angles) {
    if (a.stamp_ns < ref_ns - 1'000'000'000 || (!first && a.stamp_ns - last_ns < kAngleStepNs)) continue;
    first = false;
    last_ns = a.stamp_ns;
    mt.push_back(plot_s(seconds(a.stamp_ns - ref_ns)));
    for (int c = 0; c < kChannels; ++c) {
      md[c].push_back(((a.valid >> c) & 1u) ? json(deg(a.angle_rad[c])) : json(nullptr));
    }
  }
  p["measured"] = {{"t_s", mt}, {"deg", md}};

  json legs = json::array();
  for (int leg = 0; leg < kLegs; ++leg) {
    json l = {{"name", leg == 0 ? "left" : "right"}};
    if (s.events) {
      const EventsView::Leg& le = s.events->legs[leg];
      l["phase"] = finite_or_zero(le.phase);
      json ev = json::object();
      for (int e = 0; e < kEvents; ++e) {
        const EventsView::Countdown& ep = le.events[e];
        ev[kEventNames[e]] = {{"available", ep.available},
                              {"time_to_next_s", finite_or_zero(ep.time_to_next_s)},
                              {"std_s", finite_or_zero(ep.std_s)}};
      }
      l["events"] = ev;
    }
    legs.push_back(l);
  }
  p["legs"] = legs;
  p["events_locked"] = s.events ? s.events->locked : false;

  json sensed = json::array();
  for (const Sensed& e : s.sensed) {
    sensed.push_back({{"leg", e.leg == 0 ? "left" : "right"},
                      {"event", e.event >= 0 && e.event < 4 ? kEventNames[e.event] : "?"},
                      {"t_s", seconds(e.stamp_ns - ref_ns)}, {"age_s", seconds(now_ns - e.receipt_ns)},
                      {"confidence", finite_or_zero(e.confidence)}, {"source", e.source}});
  }
  p["sensed"] = sensed;
  return p;
}

}  // namespace gaitcast::dashboard
