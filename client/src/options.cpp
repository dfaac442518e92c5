// gaitcast::client::Options from the environment and the names of Status: no DDS entity here.
#include <cstdlib>
#include <string>

#include "dds/participant.hpp"
#include "gaitcast/client.hpp"

namespace gaitcast::client {

const char* to_string(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kNotLocked: return "not locked";
    case Status::kNoEstimate: return "no estimate yet";
    case Status::kStale: return "stale";
    case Status::kServiceAbsent: return "service absent";
    case Status::kTimedOut: return "timed out";
    case Status::kUnknownSubject: return "unknown subject";
    case Status::kBadRequest: return "bad request";
    case Status::kClosed: return "client closed";
    case Status::kError: return "error";
  }
  return "?";
}

Options Options::from_environment(const std::string& subject) {
  Options o;
  o.subject = subject;
  if (const char* d = std::getenv("GAITCAST_DDS_DOMAIN"); d != nullptr && *d != '\0') {
    char* end = nullptr;
    const long v = std::strtol(d, &end, 10);
    if (*end != '\0' || v < 0 || v > 232) throw ClientError(std::string("GAITCAST_DDS_DOMAIN is not 0..232: ") + d);
    o.domain = static_cast<int>(v);
  }
  if (const char* p = std::getenv("GAITCAST_DDS_PROFILE")) o.profile = p;
  if (const char* t = std::getenv("GAITCAST_DDS_TRANSPORTS")) o.shared_memory = std::string(t) == "udp+shm";
  try {
    o.exclusive_ownership = dds::ownership_from_environment() == dds::Ownership::kExclusive;
  } catch (const dds::DdsError& e) {
    throw ClientError(e.what());
  }
  return o;
}

}  // namespace gaitcast::client
