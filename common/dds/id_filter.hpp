#pragma once
/// @file id_filter.hpp
/// @brief A content filter on the leading id string of gaitcast samples, read straight from
///        the serialized payload.
///
/// Why not Fast DDS's default (DDSSQL) filter: it evaluates every received sample by
/// deserializing it into DynamicData, and in 2.9 that path throws and catches C++ exceptions
/// per sample. Exception unwinding takes a process-wide lock (_Unwind_Find_FDE), so ten horizon
/// clients in one process, each reading every reply and dropping the nine tenths that are not
/// theirs, serialised on that lock (measured and profiled: docs/reliability.md "Soak"). This
/// filter compares a few bytes of the payload instead.
///
/// What it filters: every gaitcast type that readers filter starts with its id, a string
/// (JointState, GaitState, GaitEvents: subject_id; HorizonRequest, HorizonReply: client_id;
/// idl/gaitcast.idl). The expression is the subset of DDSSQL that gaitcast uses, so the same
/// text means the same with the default filter:
///     <field> = 'literal' | <field> = %n | <field> LIKE 'pattern' | <field> LIKE %n
/// joined by OR (case-insensitive keywords), where <field> must be the type's leading member
/// and LIKE patterns use '%' (any run) and '_' (one character).
///
/// A payload it cannot read (unknown encapsulation, truncated) passes, so that the reader's
/// normal deserialization rejects it and counts it (Topic::deserialize_failures): the filter
/// never drops a sample silently that it did not positively recognise as someone else's.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gaitcast::dds {

/// The filter class name registered on every participant that creates a filtered topic.
inline constexpr const char* kIdFilterClass = "GAITCAST_ID";

/// The leading string member of the gaitcast type `type_name` (e.g. "gaitcast::msg::JointState"
/// -> "subject_id"), or nullopt for types this filter does not know.
std::optional<std::string> id_field_of(std::string_view type_name);

/// SQL LIKE: '%' matches any run of characters (also none), '_' exactly one.
bool like_match(std::string_view pattern, std::string_view text);

/// The first member of a serialized sample when it is a string: the payload starts with the
/// 4-byte RTPS encapsulation (CDR or XCDR2 plain, either endianness), then uint32 length
/// (including the terminating NUL) and the characters. nullopt when the payload is not that.
std::optional<std::string_view> leading_string(const std::uint8_t* data, std::size_t length);

/// A parsed expression: the id matches when it equals one of `equals` or matches one of
/// `patterns`.
struct IdFilterSpec {
  std::string field;
  std::vector<std::string> equals;
  std::vector<std::string> patterns;

  bool matches(std::string_view id) const;
};

/// Parses `expression` with its %n `parameters` (each a quoted string literal, as DDSSQL wants
/// them). Returns nullopt and sets `error` when it is not the supported subset.
std::optional<IdFilterSpec> parse_id_filter(std::string_view expression, const std::vector<std::string>& parameters,
                                            std::string& error);

}  // namespace gaitcast::dds
