# gaitcast_dds: RAII Fast DDS participant/topic/writer/reader, QoS profiles, request/reply.
# Middleware only: no math, no logger (it reports through Fast DDS's log, which
# gaitcast_runtime routes into spdlog).
add_library(gaitcast_dds STATIC
  participant.cpp
  endpoint_qos.cpp
  endpoint_status.cpp
  endpoints.cpp
  topic.cpp
  id_filter.cpp
  id_filter_factory.cpp
  message_bounds.cpp
  request_reply.cpp
)
# Headers are included as "dds/<name>.hpp", like the rest of common/.
gaitcast_layer_includes(gaitcast_dds dds ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitcast_dds PUBLIC gaitcast_idl fastrtps fastcdr)
set_target_properties(gaitcast_dds PROPERTIES POSITION_INDEPENDENT_CODE ON)
