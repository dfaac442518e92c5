#pragma once
/// @file message_bounds.hpp
/// @brief Checks that a sample respects the string and sequence bounds declared in the IDL.
///
/// Why this exists: the code fastddsgen 2.3 generates does NOT check sequence bounds. It
/// serializes a sequence<double, 64> of 65 elements without complaint (the writer sizes the
/// payload from the actual sample) and the reader deserializes it just as happily. So
/// Writer<T> checks every sample before writing and Reader<T> drops (and counts) samples from
/// other writers that break the bounds.
/// Bounded strings are different: string<N> becomes eprosima::fastrtps::fixed_string<N>, whose
/// assignment silently TRUNCATES to N characters (also on receipt). They can never exceed their
/// bound, but two long ids can collide into one key: validate ids (kMaxIdLength) where they
/// enter the system (configuration, command line) and refuse over-long ones.
/// A test compares these checks with the bounds in the generated TypeObjects, so editing the
/// IDL without updating this file fails the tests.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include <gaitcast.h>

namespace gaitcast::dds {

/// Bound of every id string in the IDL: subject_id, client_id, service, instance, reason.
inline constexpr std::size_t kMaxIdLength = 32;

/// The first member that exceeds its IDL bound, as "Type.member", or nullptr when all fit.
const char* bounds_violation(const msg::JointState& sample);
const char* bounds_violation(const msg::GaitState& sample);
const char* bounds_violation(const msg::GaitEvents& sample);
const char* bounds_violation(const msg::SensedGaitEvent& sample);
const char* bounds_violation(const msg::HorizonRequest& sample);
const char* bounds_violation(const msg::HorizonReply& sample);
const char* bounds_violation(const msg::ServiceStatus& sample);

/// One bounded member as checked above (for the test against the generated TypeObjects).
struct CheckedBound {
  std::string_view type;    ///< e.g. "GaitState"
  std::string_view member;  ///< e.g. "x_star"
  std::uint32_t bound;      ///< maximum characters or elements
};
const std::vector<CheckedBound>& checked_bounds();

}  // namespace gaitcast::dds
