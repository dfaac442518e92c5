# gaitcast_svc (folder services/svc, headers "svc/<name>.hpp", namespace gaitcast::svc): what the
# services share around their DDS entities — the service configuration (JSON file + command
# line), to_msg/from_msg conversions, reject reasons, the model file, the ServiceStatus writer and
# the common main(). The DDS-free utilities they use are in common/runtime.
add_library(gaitcast_svc STATIC
  service_config.cpp
  service_main.cpp
  conversions.cpp
  reject_reason.cpp
  status_publisher.cpp
  model_file.cpp
)
gaitcast_layer_includes(gaitcast_svc svc ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitcast_svc
  PUBLIC gaitcast_core gaitcast_dds gaitcast_runtime nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11)
