#include "data/event_sensor_sim.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "data/synth_rng.hpp"

namespace gaitcast {

namespace {
void require(bool ok, const std::string& key, double value, const char* range) {
  if (!ok) {
    std::ostringstream os;
    os << "event_sensor." << key << " = " << value << " is invalid (allowed: " << range << ")";
    throw std::invalid_argument(os.str());
  }
}
}  // namespace

void validate(const EventSensorConfig& c) {
  require(std::isfinite(c.delay_s) && c.delay_s >= 0.0 && c.delay_s <= 1.0, "delay_s", c.delay_s, "[0, 1] s");
  require(std::isfinite(c.jitter_s) && c.jitter_s >= 0.0 && c.jitter_s <= 1.0, "jitter_s", c.jitter_s, "[0, 1] s");
  require(std::isfinite(c.miss) && c.miss >= 0.0 && c.miss < 1.0, "miss", c.miss, "[0, 1)");
  require(std::isfinite(c.false_rate_hz) && c.false_rate_hz >= 0.0 && c.false_rate_hz <= 10.0, "false_rate_hz",
          c.false_rate_hz, "[0, 10] Hz");
  for (std::size_t i = 0; i < c.events.size(); ++i)
    for (std::size_t j = i + 1; j < c.events.size(); ++j)
      if (c.events[i] == c.events[j])
        throw std::invalid_argument(std::string("event_sensor.events: ") + to_string(c.events[i]) + " is repeated");
}

std::vector<GaitEvent> parse_event_kinds(const std::string& text) {
  std::vector<GaitEvent> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto ev = parse_event(item);
    if (!ev) throw std::invalid_argument("event sensor: '" + item + "' is not an event (allowed: IC, FF, HO, TO)");
    if (std::find(out.begin(), out.end(), *ev) != out.end())
      throw std::invalid_argument("event sensor: '" + item + "' is repeated");
    out.push_back(*ev);
  }
  if (out.empty()) throw std::invalid_argument("event sensor: no events given (e.g. IC,TO)");
  return out;
}

std::string to_string(const std::vector<GaitEvent>& kinds) {
  std::string s;
  for (GaitEvent ev : kinds) s += (s.empty() ? "" : ",") + std::string(to_string(ev));
  return s;
}

std::vector<SensedEvent> simulate_event_sensor(const std::vector<EventMark>& recorded, double t_begin,
                                               double t_end, const EventSensorConfig& cfg, std::uint64_t stream) {
  validate(cfg);
  std::vector<SensedEvent> out;
  if (!cfg.enabled()) return out;
  synth_detail::Rng rng(synth_detail::splitmix64(cfg.seed) ^ synth_detail::splitmix64(stream + 0x5E45ull));
  auto sensed = [&](GaitEvent ev) { return std::find(cfg.events.begin(), cfg.events.end(), ev) != cfg.events.end(); };
  for (const EventMark& m : recorded) {
    // Draw every variate for every recorded event, so one setting does not shift another's stream.
    const double u_miss = rng.uniform();
    const double err = std::clamp(rng.normal(), -3.0, 3.0) * cfg.jitter_s;
    if (!sensed(m.event) || u_miss < cfg.miss) continue;
    SensedEvent s;
    s.mark = m;
    s.mark.time_s = m.time_s + err;
    s.arrival_s = std::max(m.time_s + cfg.delay_s, s.mark.time_s);  // causal: never before its stamp
    if (s.arrival_s < t_begin || s.arrival_s > t_end) continue;
    out.push_back(s);
  }
  if (cfg.false_rate_hz > 0.0 && t_end > t_begin) {
    for (Leg leg : {Leg::Left, Leg::Right}) {
      // Poisson process: exponential gaps.
      for (double t = t_begin;;) {
        t += -std::log(1.0 - rng.uniform()) / cfg.false_rate_hz;
        if (t > t_end) break;
        SensedEvent s;
        s.mark.time_s = t;
        s.mark.leg = leg;
        s.mark.event = cfg.events[std::min(cfg.events.size() - 1, static_cast<std::size_t>(rng.uniform() * cfg.events.size()))];
        s.arrival_s = std::min(t_end, t + cfg.delay_s);
        s.spurious = true;
        out.push_back(s);
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const SensedEvent& a, const SensedEvent& b) { return a.arrival_s < b.arrival_s; });
  return out;
}

}  // namespace gaitcast
