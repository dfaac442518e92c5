add_executable(gaitcast
  main.cpp
  cmd_synth.cpp
  cmd_train.cpp
  cmd_model_info.cpp
  cmd_validate.cpp
)
target_link_libraries(gaitcast PRIVATE gaitcast_core gaitcast_validation CLI11::CLI11)
# validate runs the figure script from the binary's folder (build/bin).
configure_file(plot_validation.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_validation.py COPYONLY)
