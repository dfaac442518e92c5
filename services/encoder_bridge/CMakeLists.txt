# Sources and the JointState pipeline as a library: the system tests regenerate exactly what
# the bridge publishes, to compare the services with the core library.
add_library(gaitcast_bridge STATIC
  replay_source.cpp
  synthetic_source.cpp
  joint_pipeline.cpp
  simulated_foot_sensor.cpp
  bridge_config.cpp
  bridge_app.cpp
)
target_include_directories(gaitcast_bridge PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(gaitcast_bridge PUBLIC gaitcast_svc)
add_executable(gaitcast-encoder-bridge main.cpp)
target_link_libraries(gaitcast-encoder-bridge PRIVATE gaitcast_bridge)
