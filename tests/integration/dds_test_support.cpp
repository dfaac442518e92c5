#include "dds_test_support.hpp"

#include <filesystem>
#include <fstream>

#include <fastrtps/xmlparser/XMLProfileManager.h>

namespace gaitcast::dds::test {

void disable_intraprocess_delivery() {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
}

ParticipantPtr make_participant(std::uint32_t domain_id, const std::string& name,
                                LoopbackTransports transports) {
  ParticipantConfig config;
  config.domain_id = domain_id;
  config.name = name;
  config.loopback_transports = transports;
  return Participant::create(config);
}

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::set<std::string> own_fastdds_shm_files() {
  std::set<std::string> files;
  const std::string prefix = "/dev/shm/fastrtps_";
  std::error_code ec;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    std::error_code link_ec;
    const std::string target = std::filesystem::read_symlink(fd.path(), link_ec).string();
    if (!link_ec && target.rfind(prefix, 0) == 0) files.insert(target);
  }
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto pos = line.find(prefix);
    if (pos != std::string::npos) files.insert(line.substr(pos));
  }
  return files;
}

}  // namespace gaitcast::dds::test
