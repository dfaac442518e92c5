add_executable(gaitcast
  main.cpp
  cmd_synth.cpp
  cmd_train.cpp
  cmd_model_info.cpp
)
target_link_libraries(gaitcast PRIVATE gaitcast_core CLI11::CLI11)
