#pragma once
/// @file peer_runner.hpp
/// @brief Streams one trial through a peer baseline and scores it with gaitcast's own scoring
/// (validation/scoring.hpp): phase against the IC-interpolated phase at every instant, events
/// from the last prediction at or before t_event − 0.2 s, warm-up stride apart.
///
/// Instants are gaitcast's: after each sample from the second on (the first only starts
/// gaitcast's differentiator), at the time gaitcast's estimate refers to, t − input_delay_s, so
/// both have seen the same samples when queried. An instant where the peer has no prediction is
/// counted (`instants_without_prediction`), its events as `events_not_locked`.

#include <memory>
#include <vector>

#include "validation/metrics.hpp"
#include "validation/peers/peer_baseline.hpp"
#include "validation/scoring.hpp"
#include "validation/trial_truth.hpp"

namespace gaitcast::validation {

/// A sensed event as the controller receives it: the event and when it arrives (>= its time).
struct ArrivingEvent {
  EventObservation event;
  double arrival_s = 0.0;
};

/// `sensed` in any order (sorted here by arrival); `model_has`: events the fold model has
/// (others are excluded and counted, as for gaitcast).
/// `snapshots_out`, when given, receives every instant's event predictions (for tests).
ModelRun run_peer(PeerBaseline& peer, const TrialTruth& truth, int trial_index, std::vector<ArrivingEvent> sensed,
                  double warmup_end_s, const std::array<bool, kEvents>& model_has, double input_delay_s = 0.0,
                  std::vector<EventSnapshot>* snapshots_out = nullptr);

}  // namespace gaitcast::validation
