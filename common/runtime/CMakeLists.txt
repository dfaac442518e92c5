# gaitcast_runtime: what every service process needs around its DDS entities: spdlog setup,
# rate-limited warnings, Fast DDS log routing, SIGINT/SIGTERM handling, hand-off queues,
# removal of /dev/shm files left by dead Fast DDS processes, the configuration schema, the
# monotonic clock, latency statistics and the stall watchdog. No math, no DDS entities.
find_package(Threads REQUIRED)

# gaitcast_file_security: refusal of writable-by-others model/config files (file_security.hpp).
# No dependencies (POSIX only), so tools and tests can use it without spdlog or Fast DDS.
add_library(gaitcast_file_security STATIC file_security.cpp)
gaitcast_layer_includes(gaitcast_file_security runtime ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(gaitcast_file_security PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(gaitcast_runtime STATIC
  logging.cpp
  rate_limited_log.cpp
  fastdds_log.cpp
  stop_signal.cpp
  shm_cleanup.cpp
  config_schema.cpp
  latency_stats.cpp
  stall_watchdog.cpp
  sd_notify.cpp
)
gaitcast_layer_includes(gaitcast_runtime runtime ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitcast_runtime PUBLIC gaitcast_file_security spdlog::spdlog fastrtps Threads::Threads
  nlohmann_json::nlohmann_json)
set_target_properties(gaitcast_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
