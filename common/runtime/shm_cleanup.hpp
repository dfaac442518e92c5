#pragma once
/// @file shm_cleanup.hpp
/// @brief Removes Fast DDS shared-memory files left in /dev/shm by processes that died.
///
/// Fast DDS's shared-memory transport creates, per participant, a segment
/// (fastrtps_<16 hex>) and per listening port a port file (fastrtps_port<N>) plus a named
/// semaphore (sem.fastrtps_port<N>_mutex); each has a lock file "<name>_el" that the owning
/// process keeps flock()ed while it lives. A killed process leaves all of them behind.
/// Like `fastdds shm clean` (/usr/share/fastdds/shm/clean.py), a file set is stale exactly
/// when its lock file can be flock()ed exclusively: a live owner (any process, including
/// other users' services and this one) holds that lock, so its files are never touched.
/// Remaining race, shared with fastdds shm clean: a participant that is starting at the same
/// moment may not hold its port lock yet, so run this once at start-up, before creating
/// participants.

#include <filesystem>
#include <string>
#include <vector>

namespace gaitcast::runtime {

struct ShmCleanupReport {
  std::vector<std::string> removed;  ///< file names removed
  int stale_sets = 0;                ///< segments and ports found stale (and removed)
  int in_use = 0;                    ///< segments and ports whose owner is alive
  int errors = 0;                    ///< files that could not be inspected or removed
};

ShmCleanupReport clean_stale_fastdds_shm(const std::filesystem::path& dir = "/dev/shm");

}  // namespace gaitcast::runtime
