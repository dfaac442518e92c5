#include "validation/subject_timing.hpp"

#include <memory>

#include "validation/trial_truth.hpp"

namespace gaitcast::validation {

SubjectTiming learn_subject_timing(const GaitModel& model, const Dataset& walk, const TrialRunConfig& run) {
  TrialRunConfig rc = run;
  rc.record_instants = rc.record_snapshots = false;
  rc.calibration_walk_s = 0.0;
  rc.event_sensor = EventSensorConfig{};
  for (GaitEvent ev : kAllEvents)
    if (model.has_event(ev)) rc.event_sensor.events.push_back(ev);  // every marked event, no delay or jitter
  const auto shared = std::make_shared<const GaitModel>(model);
  SubjectTiming sum;
  for (std::size_t t = 0; t < walk.trials.size(); ++t) {
    const TrialTruth truth(walk.trials[t], rc.filter);
    const TrialRun tr = run_trial(truth, static_cast<int>(t), shared, rc);
    for (std::size_t l = 0; l < sum.offset.size(); ++l)
      for (std::size_t k = 0; k < sum.offset[l].size(); ++k) {
        sum.offset[l][k] += tr.timing.offset[l][k] * tr.timing.events[l][k];
        sum.events[l][k] += tr.timing.events[l][k];
      }
  }
  for (std::size_t l = 0; l < sum.offset.size(); ++l)
    for (std::size_t k = 0; k < sum.offset[l].size(); ++k)
      if (sum.events[l][k] > 0) sum.offset[l][k] /= sum.events[l][k];
  return sum;
}

}  // namespace gaitcast::validation
