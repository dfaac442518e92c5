add_library(gaitcast_estimator_service STATIC
  estimator_service_config.cpp
  subject_slot.cpp
  subject_slot_events.cpp
  worker_pool.cpp
  estimator_app.cpp
)
target_include_directories(gaitcast_estimator_service PUBLIC ${CMAKE_SOURCE_DIR}/services)
target_link_libraries(gaitcast_estimator_service PUBLIC gaitcast_svc)
add_executable(gaitcast-estimator main.cpp)
target_link_libraries(gaitcast-estimator PRIVATE gaitcast_estimator_service)
