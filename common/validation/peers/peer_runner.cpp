#include "validation/peers/peer_runner.hpp"

#include <algorithm>
#include <cmath>

#include "validation/scoring.hpp"

namespace gaitcast::validation {

ModelRun run_peer(PeerBaseline& peer, const TrialTruth& truth, int trial_index, std::vector<ArrivingEvent> sensed,
                  double warmup_end_s, const std::array<bool, kEvents>& model_has, double input_delay_s,
                  std::vector<EventSnapshot>* snapshots_out) {
  const Trial& trial = truth.trial();
  std::stable_sort(sensed.begin(), sensed.end(),
                   [](const ArrivingEvent& a, const ArrivingEvent& b) { return a.arrival_s < b.arrival_s; });
  ModelRun run;
  std::vector<EventSnapshot> snaps;
  snaps.reserve(static_cast<std::size_t>(trial.samples()));
  std::size_t next = 0;
  PeerPrediction p;
  bool ever = false;
  for (Eigen::Index i = 0; i < trial.samples(); ++i) {
    const double t = trial.time_s(i);
    // Strictly causal: an event is delivered once it has arrived, before the sample at t.
    for (; next < sensed.size() && sensed[next].arrival_s <= t; ++next) peer.on_sensed_event(sensed[next].event);
    peer.on_sample(t, trial.angles_rad.row(i).transpose());
    if (i == 0) continue;  // gaitcast's instants start at the second sample
    const double tq = t - input_delay_s;  // the time gaitcast's estimate after this sample refers to
    const bool warm = tq < warmup_end_s;
    const std::string prefix = warm ? "warmup_" : "";
    if (warm) ++run.excluded["instants_in_warmup"];
    EventSnapshot snap;
    snap.t_s = tq;
    snap.locked = peer.predict(tq, p);
    if (!snap.locked) {
      ++run.excluded[prefix + "instants_without_prediction"];
    } else {
      ever = true;
      MetricBlock& blk = warm ? run.warmup : run.main;
      ++blk.instants;
      score_phase(truth, tq, p.phase[0], p.phase[1], blk, run.excluded, prefix);
      for (int r = 0; r < kRules; ++r)  // a peer has one rule: the same values under both keys
        for (int l = 0; l < kLegs; ++l)
          for (int k = 0; k < kEvents; ++k) {
            snap.at_s[r][l][k] = p.next_event_s[static_cast<std::size_t>(l)][static_cast<std::size_t>(k)];
            snap.std_s[r][l][k] = std::numeric_limits<double>::quiet_NaN();
          }
    }
    snaps.push_back(snap);
  }
  score_events(trial.events, trial_index, model_has, snaps, warmup_end_s, run);
  if (snapshots_out) *snapshots_out = snaps;
  // The same counters as gaitcast's run (trial_runner.cpp), so the two can be compared.
  run.sensed_events["reported"] += static_cast<std::int64_t>(sensed.size());
  run.sensed_events["delivered"] += static_cast<std::int64_t>(next);
  const std::int64_t rejected = peer.events_rejected();
  if (rejected > 0) run.sensed_events["rejected_by_peer"] += rejected;
  run.trials_never_locked = ever ? 0 : 1;
  return run;
}

}  // namespace gaitcast::validation
