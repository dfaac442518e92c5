add_subdirectory(cli)
if(GAITCAST_BUILD_DDS)
  # The three DDS services (docs/services.md) and the example controller client.
  add_subdirectory(common)
  add_subdirectory(encoder_bridge)
  add_subdirectory(estimator)
  add_subdirectory(prediction)
  add_subdirectory(examples)
endif()
