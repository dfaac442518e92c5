#include "dds/message_bounds.hpp"

#include <tuple>
#include <type_traits>
#include <utility>

namespace gaitcast::dds {

namespace {

// The IDL writes array sizes as literals (a fastddsgen 2.3 bug, see gaitcast.idl); make sure
// they agree with the exported constants.
template <class Array>
constexpr std::size_t extent_of() {
  return std::tuple_size<std::remove_cv_t<std::remove_reference_t<Array>>>::value;
}
static_assert(extent_of<decltype(std::declval<msg::JointState&>().angle_rad())>() == msg::JOINT_COUNT);
static_assert(extent_of<decltype(std::declval<msg::JointState&>().velocity_valid())>() == msg::JOINT_COUNT);
static_assert(extent_of<decltype(std::declval<msg::HorizonPrediction&>().jerk_std_rad_s3())>() == msg::JOINT_COUNT);
static_assert(extent_of<decltype(std::declval<msg::LegEvents&>().events())>() == msg::EVENT_COUNT);
static_assert(extent_of<decltype(std::declval<msg::GaitEvents&>().legs())>() == msg::LEG_COUNT);
static_assert(extent_of<decltype(std::declval<msg::GaitState&>().angle_rad())>() == msg::JOINT_COUNT);
static_assert(extent_of<decltype(std::declval<msg::HorizonReply&>().angle_valid())>() == msg::JOINT_COUNT);
static_assert(extent_of<decltype(std::declval<msg::GaitState&>().event_phase_offset())>() ==
              msg::LEG_COUNT * msg::EVENT_COUNT);
static_assert(extent_of<decltype(std::declval<msg::GaitState&>().sensed_event_age_s())>() ==
              msg::LEG_COUNT * msg::EVENT_COUNT);
static_assert(extent_of<decltype(std::declval<msg::GaitState&>().sensed_stride_s())>() == msg::LEG_COUNT);
static_assert(extent_of<decltype(std::declval<msg::GaitState&>().sensed_report_age_s())>() ==
              msg::LEG_COUNT * msg::EVENT_COUNT);
// The covariance bound is the upper triangle of the largest state, n = MAX_MODES + 3.
static_assert(msg::MAX_COVARIANCE == (msg::MAX_MODES + 3) * (msg::MAX_MODES + 4) / 2);

// String bounds are not exported as constants by fastddsgen; they repeat the IDL here and
// test_message_bounds compares them with the generated TypeObjects. (fixed_string<N> already
// keeps strings within them; checked anyway so a change of that mapping cannot slip through.)
constexpr std::uint32_t kIdLength = kMaxIdLength;
constexpr std::uint32_t kModelIdLength = 64;
constexpr std::uint32_t kReplyDetailLength = 64;
constexpr std::uint32_t kStatusDetailLength = 128;

template <class Container>
bool fits(const Container& c, std::uint32_t bound) {
  return c.size() <= bound;
}

}  // namespace

const char* bounds_violation(const msg::JointState& s) {
  if (!fits(s.subject_id(), kIdLength)) return "JointState.subject_id";
  return nullptr;
}

const char* bounds_violation(const msg::GaitState& s) {
  if (!fits(s.subject_id(), kIdLength)) return "GaitState.subject_id";
  if (!fits(s.model_id(), kModelIdLength)) return "GaitState.model_id";
  if (!fits(s.x_star(), msg::MAX_MODES)) return "GaitState.x_star";
  if (!fits(s.x_star_std(), msg::MAX_MODES)) return "GaitState.x_star_std";
  if (!fits(s.covariance(), msg::MAX_COVARIANCE)) return "GaitState.covariance";
  return nullptr;
}

const char* bounds_violation(const msg::GaitEvents& s) {
  if (!fits(s.subject_id(), kIdLength)) return "GaitEvents.subject_id";
  return nullptr;
}

const char* bounds_violation(const msg::SensedGaitEvent& s) {
  if (!fits(s.subject_id(), kIdLength)) return "SensedGaitEvent.subject_id";
  if (!fits(s.source_id(), kIdLength)) return "SensedGaitEvent.source_id";
  return nullptr;
}

const char* bounds_violation(const msg::HorizonRequest& s) {
  if (!fits(s.client_id(), kIdLength)) return "HorizonRequest.client_id";
  if (!fits(s.subject_id(), kIdLength)) return "HorizonRequest.subject_id";
  if (!fits(s.horizons_s(), msg::MAX_HORIZONS)) return "HorizonRequest.horizons_s";
  return nullptr;
}

const char* bounds_violation(const msg::HorizonReply& s) {
  if (!fits(s.client_id(), kIdLength)) return "HorizonReply.client_id";
  if (!fits(s.subject_id(), kIdLength)) return "HorizonReply.subject_id";
  if (!fits(s.detail(), kReplyDetailLength)) return "HorizonReply.detail";
  if (!fits(s.predictions(), msg::MAX_HORIZONS)) return "HorizonReply.predictions";
  return nullptr;
}

const char* bounds_violation(const msg::ServiceStatus& s) {
  if (!fits(s.service(), kIdLength)) return "ServiceStatus.service";
  if (!fits(s.instance(), kIdLength)) return "ServiceStatus.instance";
  if (!fits(s.detail(), kStatusDetailLength)) return "ServiceStatus.detail";
  if (!fits(s.rejected_by_reason(), msg::MAX_REASONS)) return "ServiceStatus.rejected_by_reason";
  for (const auto& r : s.rejected_by_reason()) {
    if (!fits(r.reason(), kIdLength)) return "RejectCount.reason";
  }
  return nullptr;
}

const std::vector<CheckedBound>& checked_bounds() {
  static const std::vector<CheckedBound> bounds = {
      {"JointState", "subject_id", kIdLength},
      {"GaitState", "subject_id", kIdLength},
      {"GaitState", "model_id", kModelIdLength},
      {"GaitState", "x_star", msg::MAX_MODES},
      {"GaitState", "x_star_std", msg::MAX_MODES},
      {"GaitState", "covariance", msg::MAX_COVARIANCE},
      {"GaitEvents", "subject_id", kIdLength},
      {"SensedGaitEvent", "subject_id", kIdLength},
      {"SensedGaitEvent", "source_id", kIdLength},
      {"HorizonRequest", "client_id", kIdLength},
      {"HorizonRequest", "subject_id", kIdLength},
      {"HorizonRequest", "horizons_s", msg::MAX_HORIZONS},
      {"HorizonReply", "client_id", kIdLength},
      {"HorizonReply", "subject_id", kIdLength},
      {"HorizonReply", "detail", kReplyDetailLength},
      {"HorizonReply", "predictions", msg::MAX_HORIZONS},
      {"ServiceStatus", "service", kIdLength},
      {"ServiceStatus", "instance", kIdLength},
      {"ServiceStatus", "detail", kStatusDetailLength},
      {"ServiceStatus", "rejected_by_reason", msg::MAX_REASONS},
      {"RejectCount", "reason", kIdLength},
  };
  return bounds;
}

}  // namespace gaitcast::dds
