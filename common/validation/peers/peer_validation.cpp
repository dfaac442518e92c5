#include "validation/peers/peer_validation.hpp"

#include <stdexcept>

#include "validation/peers/adaptive_oscillator.hpp"
#include "validation/peers/timer_peer.hpp"

namespace gaitcast::validation {

const std::vector<std::string>& peer_names() {
  static const std::vector<std::string> names{"timer", "adaptive_oscillator"};
  return names;
}

std::shared_ptr<const PeerSettings> fit_fold_peers(const Dataset& train, const GaitModel& model,
                                                   const PeerValidationConfig& cfg, int fold, PeerResults& out) {
  PeerFoldInfo info;
  info.fold = fold;
  try {
    info.settings = std::make_shared<const PeerSettings>(train_peers(train, model, cfg.sensed, cfg.training));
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
