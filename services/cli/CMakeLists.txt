add_executable(gaitcast
  main.cpp
)
target_link_libraries(gaitcast PRIVATE gaitcast_core CLI11::CLI11)
