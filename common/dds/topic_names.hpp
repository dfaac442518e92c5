#pragma once
/// @file topic_names.hpp
/// @brief The project's DDS topic names (docs/topics.md has types, keys, QoS and rates).
///
/// Scheme: "gaitcast/<noun>" for streams, "gaitcast/<service>/<request|reply>" for a
/// request/reply pair. A ROS 2 application sees them as "/gaitcast/..." only if they carry the
/// "rt/" prefix and ROS-mangled type names; see docs/topics.md.

namespace gaitcast::dds {

inline constexpr const char* kJointStateTopic = "gaitcast/joint_state";
inline constexpr const char* kSensedEventTopic = "gaitcast/sensed_events";
inline constexpr const char* kGaitStateTopic = "gaitcast/gait_state";
inline constexpr const char* kGaitEventsTopic = "gaitcast/gait_events";
inline constexpr const char* kHorizonRequestTopic = "gaitcast/horizon/request";
inline constexpr const char* kHorizonReplyTopic = "gaitcast/horizon/reply";
inline constexpr const char* kServiceStatusTopic = "gaitcast/service_status";
/// Decimated copies of gait_state and gait_events for viewers (docs/method.md G55).
inline constexpr const char* kGaitStateMonitorTopic = "gaitcast/monitor/gait_state";
inline constexpr const char* kGaitEventsMonitorTopic = "gaitcast/monitor/gait_events";

}  // namespace gaitcast::dds
