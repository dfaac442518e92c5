#pragma once
/// @file sd_notify.hpp
/// @brief systemd's readiness notification (sd_notify(3)) without libsystemd: one datagram
/// "READY=1" (or "STOPPING=1", "STATUS=...") to the AF_UNIX socket named by $NOTIFY_SOCKET, so
/// the units can be Type=notify. Outside systemd (no NOTIFY_SOCKET) it does nothing.

#include <string>
#include <string_view>

namespace gaitcast::runtime {

enum class NotifyResult { kNotConfigured, kSent, kFailed };

/// Sends `state` (newline-separated KEY=VALUE lines) to $NOTIFY_SOCKET: a path, or an abstract
/// socket when it starts with '@'. kFailed (with `error`, if given) when the variable is set but
/// the datagram could not be sent.
NotifyResult notify_systemd(std::string_view state, std::string* error = nullptr);

}  // namespace gaitcast::runtime
