#include "validation/peers/peer_validation.hpp"

#include <stdexcept>

#include "validation/peers/adaptive_oscillator.hpp"
#include "validation/peers/timer_peer.hpp"

namespace gaitcast::validation {

const std::vector<std::string>& peer_names() {
  static const std::vector<std::string> names{"timer", "adaptive_oscillator"};
  return names;
}

std::array<bool, kEvents> sensed_kinds(const EventSensorConfig& sensor) {
  std::array<bool, kEvents> out{};
  for (GaitEvent ev : sensor.events) out[static_cast<std::size_t>(ev)] = true;
  return out;
}

std::vector<ArrivingEvent> peer_sensed_events(const Trial& trial, const EventSensorConfig& sensor, int trial_index) {
  std::vector<ArrivingEvent> out;
  if (!sensor.enabled() || trial.samples() == 0) return out;
  const std::vector<SensedEvent> reports = simulate_event_sensor(
      trial.events, trial.time_s(0), trial.time_s(trial.samples() - 1), sensor, static_cast<std::uint64_t>(trial_index));
  out.reserve(reports.size());
  for (const SensedEvent& r : reports) out.push_back({{r.mark.time_s, r.mark.leg, r.mark.event}, r.arrival_s});
  return out;
}

std::shared_ptr<const PeerSettings> fit_fold_peers(const Dataset& train, const GaitModel& model,
                                                   const PeerValidationConfig& cfg, const EventSensorConfig& sensor,
                                                   int fold, PeerResults& out) {
  PeerFoldInfo info;
  info.fold = fold;
  try {
    info.settings = std::make_shared<const PeerSettings>(train_peers(train, model, sensed_kinds(sensor), cfg.training));
  } catch (const std::exception& e) {
    info.failure = e.what();
  }
  out.folds.push_back(info);
  return info.settings;
}

std::map<std::string, ModelRun> run_trial_peers(const PeerSettings& ps, const TrialTruth& truth, int trial_index,
                                                double warmup_end_s, double input_delay_s, const GaitModel& model,
                                                const std::vector<ArrivingEvent>& sensed) {
  std::array<bool, kEvents> has{};
  for (GaitEvent ev : kAllEvents) has[static_cast<std::size_t>(ev)] = model.has_event(ev);
  std::map<std::string, ModelRun> out;
  TimerPeer timer(ps.timer);
  out[timer.name()] = run_peer(timer, truth, trial_index, sensed, warmup_end_s, has, input_delay_s);
  AdaptiveOscillatorPeer ao(ps.oscillator);
  out[ao.name()] = run_peer(ao, truth, trial_index, sensed, warmup_end_s, has, input_delay_s);
  return out;
}

void merge_peer_runs(PeerResults& total, const std::map<std::string, ModelRun>& trial_runs) {
  for (const auto& [name, run] : trial_runs) total.runs[name].merge(run);
}

}  // namespace gaitcast::validation
