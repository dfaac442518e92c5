// libFuzzer target: the shared-data trial CSV reader (parse_trial_csv), angles and events.
// Input: angles text, a line "%%", events text (corpus/trial_csv). Every input must either give
// a Trial meeting its invariants or a TrialFormatError naming a real line; nothing else.
#include <cstddef>
#include <cstdint>

#include "trial_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitcast;
  const fuzz::TwoParts in = fuzz::split_two(data, size);
  const std::string angles_name = "s01_walk.csv";
  const std::string events_name = "s01_walk_events.csv";
  const TrialReadOptions opt;
  try {
    const Trial t = parse_trial_csv(in.first, in.second, angles_name, events_name, opt);
    fuzz::check_trial(t, opt);
    fuzz::note("trial: " + std::to_string(t.samples()) + " samples, " + std::to_string(t.events.size()) + " events");
  } catch (const TrialFormatError& e) {
    fuzz::check_error(e, in.first, angles_name, in.second, events_name);
    fuzz::note(e.what());
  }
  return 0;
}
