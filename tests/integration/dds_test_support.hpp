#pragma once
// Helpers shared by the DDS integration tests.
//
// Network safety: every participant here is built by dds::Participant with no profile, i.e.
// from the loopback-only QoS; nothing in these tests creates a participant with default QoS.
// Domain ids 140-159 are reserved for these tests, one per TEST, so ctest -j runs (and other
// developers' runs on the same machine) do not see each other's samples.

#include <chrono>
#include <functional>
#include <set>
#include <string>
#include <thread>

#include "dds/participant.hpp"

namespace gaitcast::dds::test {

/// Makes Fast DDS deliver through the transports even between participants of one process,
/// so serialization and UDP/shared memory are really exercised. Call before creating any
/// participant.
void disable_intraprocess_delivery();

ParticipantPtr make_participant(std::uint32_t domain_id, const std::string& name,
                                LoopbackTransports transports = LoopbackTransports::kUdpAndShm);

/// Polls `condition` until true or `timeout`.
bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout);

/// /dev/shm/fastrtps_* paths this process has open (fds) or mapped.
std::set<std::string> own_fastdds_shm_files();

}  // namespace gaitcast::dds::test
