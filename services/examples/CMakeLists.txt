# A small controller client: subscribes to gait events and asks for horizons.
add_executable(gaitcast-controller-example controller_example.cpp)
target_link_libraries(gaitcast-controller-example PRIVATE gaitcast_service_common CLI11::CLI11)
