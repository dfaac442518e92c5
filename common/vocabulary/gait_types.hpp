#pragma once
/// @file gait_types.hpp
/// @brief Legs, joints, gait events and the channel layout shared by every part of gaitcast.
///
/// Units inside the core: time in seconds (double), angles in radians, angular
/// velocities in rad/s. Files on disk use degrees; conversion happens at the I/O boundary.

#include <optional>
#include <string_view>

namespace gaitcast {

constexpr int kJointsPerLeg = 3;  ///< hip, knee, ankle (paper eq. 2)
constexpr int kLegs = 2;
constexpr int kChannels = kJointsPerLeg * kLegs;  ///< measurement size, eq. (27)
constexpr int kEvents = 4;                         ///< IC, FF, HO, TO
constexpr int kModelEvents = 3;                    ///< FF, HO, TO are modelled (eq. 2); IC is s = 0

enum class Leg : int { Left = 0, Right = 1 };
enum class Joint : int { Hip = 0, Knee = 1, Ankle = 2 };
/// Gait events of Fig. 1. IC is at normalized time 0 by construction; FF/HO/TO are modelled.
enum class GaitEvent : int { IC = 0, FF = 1, HO = 2, TO = 3 };

/// Channel index in the measurement vector z (eq. 27): [hip_l knee_l ankle_l hip_r knee_r ankle_r].
constexpr int channel(Leg leg, Joint joint) {
  return static_cast<int>(leg) * kJointsPerLeg + static_cast<int>(joint);
}
/// Index of a modelled event (FF=0, HO=1, TO=2) in the model's event rows (eq. 35).
constexpr int model_event_index(GaitEvent ev) { return static_cast<int>(ev) - 1; }

constexpr Leg kAllLegs[] = {Leg::Left, Leg::Right};
constexpr Joint kAllJoints[] = {Joint::Hip, Joint::Knee, Joint::Ankle};
constexpr GaitEvent kAllEvents[] = {GaitEvent::IC, GaitEvent::FF, GaitEvent::HO, GaitEvent::TO};
constexpr GaitEvent kModelledEvents[] = {GaitEvent::FF, GaitEvent::HO, GaitEvent::TO};

const char* to_string(Leg leg);
const char* to_string(Joint joint);
const char* to_string(GaitEvent ev);
/// Channel names as in the trial CSV header: hip_l, knee_l, ..., ankle_r.
const char* channel_name(int channel);

/// "L"/"R" (also "left"/"right", case-insensitive). Empty optional when unknown.
std::optional<Leg> parse_leg(std::string_view text);
/// "IC", "FF", "HO", "TO" (case-insensitive). Empty optional when unknown.
std::optional<GaitEvent> parse_event(std::string_view text);

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace gaitcast
