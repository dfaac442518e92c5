#pragma once
// The IDL samples (idl/gaitcast.idl) as the client's plain structs, so no DDS type reaches
// <gaitcast/client.hpp>.
#include <gaitcast.h>

#include "gaitcast/client.hpp"

namespace gaitcast::client::detail {

Events to_events(const msg::GaitEvents& e, std::int64_t received_mono_ns);
GaitState to_state(const msg::GaitState& s, std::int64_t received_mono_ns);
ServiceHealth to_health(const msg::ServiceStatus& s, std::int64_t received_mono_ns);
/// The reply's payload; the status is mapped by reply_status().
Horizon to_horizon(const msg::HorizonReply& r, std::int64_t received_mono_ns);
Status reply_status(msg::ReplyStatus status);

}  // namespace gaitcast::client::detail
