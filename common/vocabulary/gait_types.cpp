#include "vocabulary/gait_types.hpp"

#include <cctype>
#include <string>

namespace gaitcast {
namespace {
std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}
}  // namespace

const char* to_string(Leg leg) { return leg == Leg::Left ? "left" : "right"; }

const char* to_string(Joint joint) {
  switch (joint) {
    case Joint::Hip: return "hip";
    case Joint::Knee: return "knee";
    case Joint::Ankle: return "ankle";
  }
  return "?";
}

const char* to_string(GaitEvent ev) {
  switch (ev) {
    case GaitEvent::IC: return "IC";
    case GaitEvent::FF: return "FF";
    case GaitEvent::HO: return "HO";
    case GaitEvent::TO: return "TO";
  }
  return "?";
}

const char* channel_name(int ch) {
  static const char* kNames[kChannels] = {"hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"};
  return (ch >= 0 && ch < kChannels) ? kNames[ch] : "?";
}

std::optional<Leg> parse_leg(std::string_view text) {
  const std::string t = lower(text);
  if (t == "l" || t == "left") return Leg::Left;
  if (t == "r" || t == "right") return Leg::Right;
  return std::nullopt;
}

std::optional<GaitEvent> parse_event(std::string_view text) {
  const std::string t = lower(text);
  if (t == "ic") return GaitEvent::IC;
  if (t == "ff") return GaitEvent::FF;
  if (t == "ho") return GaitEvent::HO;
  if (t == "to") return GaitEvent::TO;
  return std::nullopt;
}

}  // namespace gaitcast
