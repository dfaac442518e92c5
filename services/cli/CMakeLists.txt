add_executable(gaitcast
  main.cpp
  cmd_synth.cpp
  cmd_train.cpp
  cmd_model_info.cpp
  cmd_adapt.cpp
  cmd_validate.cpp
  event_sensor_options.cpp
  cmd_demo_summary.cpp
)
target_link_libraries(gaitcast PRIVATE gaitcast_core gaitcast_validation gaitcast_demo_summary CLI11::CLI11)
# validate runs the figure script from the binary's folder (build/bin).
configure_file(plot_validation.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_validation.py COPYONLY)
# `gaitcast query` is a DDS client: only with the services.
if(GAITCAST_BUILD_DDS)
  target_sources(gaitcast PRIVATE cmd_query.cpp cmd_record.cpp cmd_wait_ready.cpp)
  target_link_libraries(gaitcast PRIVATE gaitcast_svc gaitcast_record gaitcast_dds
                                         gaitcast_runtime)
  target_compile_definitions(gaitcast PRIVATE GAITCAST_WITH_DDS=1)
endif()
# `gaitcast record`'s stream-to-trials logic: no DDS, so tests link it alone.
add_library(gaitcast_record STATIC record_session.cpp)
target_include_directories(gaitcast_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitcast_record PUBLIC gaitcast_core)
# `gaitcast demo-summary`'s reading and numbers: no DDS, so tests link it alone.
add_library(gaitcast_demo_summary STATIC demo_log.cpp demo_alignment.cpp demo_summary.cpp demo_summary_print.cpp)
target_include_directories(gaitcast_demo_summary PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitcast_demo_summary PUBLIC gaitcast_core gaitcast_validation)
