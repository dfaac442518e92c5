// libFuzzer target: the OpenSim .mot/.sto reader (parse_opensim) with its events file.
// Input: motion text, a line "%%", events text (corpus/opensim). Same oracle as the CSV
// target, also with the knee sign flipped (gait2354-type models).
#include <cstddef>
#include <cstdint>

#include "trial_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitcast;
  const fuzz::TwoParts in = fuzz::split_two(data, size);
  const std::string motion_name = "s01_walk.mot";
  const std::string events_name = "s01_walk_events.csv";
  TrialReadOptions opt;
  opt.opensim_negate_knee = size % 2 == 1;  // both settings, without changing the input format
  try {
    const Trial t = parse_opensim(in.first, in.second, motion_name, events_name, opt);
    fuzz::check_trial(t, opt);
    fuzz::note("trial: " + std::to_string(t.samples()) + " samples, " + std::to_string(t.events.size()) + " events");
  } catch (const TrialFormatError& e) {
    fuzz::check_error(e, in.first, motion_name, in.second, events_name);
    fuzz::note(e.what());
  }
  return 0;
}
