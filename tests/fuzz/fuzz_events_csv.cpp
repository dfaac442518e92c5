// libFuzzer target: the events reader (parse_events_csv) on its own, with the time range and
// slack of a 10 s trial sampled at 100 Hz. Accepted events must be sorted and inside the range.
#include <cstddef>
#include <cstdint>

#include "trial_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitcast;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string name = "s01_walk_events.csv";
  constexpr double kBegin = 0.0, kEnd = 10.0, kSlack = 0.005;
  try {
    const auto events = parse_events_csv(text, name, kBegin, kEnd, kSlack);
    fuzz::note(std::to_string(events.size()) + " events");
    for (std::size_t i = 0; i < events.size(); ++i) {
      GAITCAST_FUZZ_CHECK(events[i].time_s >= kBegin && events[i].time_s <= kEnd, "event outside the range");
      if (i > 0) GAITCAST_FUZZ_CHECK(events[i].time_s >= events[i - 1].time_s, "events not sorted");
      GAITCAST_FUZZ_CHECK(static_cast<int>(events[i].leg) >= 0 && static_cast<int>(events[i].leg) < kLegs, "leg");
      GAITCAST_FUZZ_CHECK(static_cast<int>(events[i].event) >= 0 && static_cast<int>(events[i].event) < kEvents,
                          "event kind");
    }
  } catch (const TrialFormatError& e) {
    fuzz::check_error(e, text, name, {}, "");
    fuzz::note(e.what());
  }
  return 0;
}
