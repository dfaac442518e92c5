add_library(gaitcast_prediction_service STATIC
  prediction_config.cpp
  subject_store.cpp
  request_handler.cpp
  prediction_app.cpp
)
target_include_directories(gaitcast_prediction_service PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(gaitcast_prediction_service PUBLIC gaitcast_svc)
add_executable(gaitcast-prediction main.cpp)
target_link_libraries(gaitcast-prediction PRIVATE gaitcast_prediction_service)
