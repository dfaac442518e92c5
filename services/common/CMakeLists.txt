# gaitcast_service_common: what the three services share around their DDS entities —
# configuration keys (JSON file + command line), to_msg/from_msg conversions, reject reasons,
# latency statistics, the ServiceStatus writer and the common main().
add_library(gaitcast_service_common STATIC
  config_schema.cpp
  service_config.cpp
  service_main.cpp
  conversions.cpp
  reject_reason.cpp
  latency_stats.cpp
  status_publisher.cpp
  model_file.cpp
  stall_watchdog.cpp
)
# Included as "common/<name>.hpp" (the core's own headers are "gait/...", "data/...", "dds/...").
target_include_directories(gaitcast_service_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(gaitcast_service_common
  PUBLIC gaitcast_core gaitcast_dds gaitcast_runtime nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11)
