#pragma once
/// @file id_filter_factory.hpp
/// @brief Fast DDS glue of the id filter (id_filter.hpp): the IContentFilterFactory that
///        participants register under kIdFilterClass.

#include <fastdds/dds/domain/DomainParticipant.hpp>

namespace gaitcast::dds {

/// Registers the id filter factory on `participant` unless it already is. False when Fast DDS
/// refuses (then filtered topics with kIdFilterClass cannot be created there).
bool ensure_id_filter_registered(eprosima::fastdds::dds::DomainParticipant& participant);

}  // namespace gaitcast::dds
