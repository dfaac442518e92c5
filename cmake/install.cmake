# `cmake --install build --prefix P`: executables, libraries, headers as <gaitcast/...>, the
# CMake package (find_package(gaitcast CONFIG) gives gaitcast::client and gaitcast::core),
# the Python module (client/CMakeLists.txt), DDS profiles, example configs and systemd units.
include(CMakePackageConfigHelpers)
set(GAITCAST_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gaitcast)

set(gaitcast_programs gaitcast)
if(GAITCAST_BUILD_DDS)
  list(APPEND gaitcast_programs gaitcast-encoder-bridge gaitcast-estimator gaitcast-prediction
       gaitcast-controller-example gaitcast-demo-logger gaitcast-controller-example-c)
  if(TARGET gaitcast-dashboard)  # only when cpp-httplib was found (services/dashboard)
    list(APPEND gaitcast_programs gaitcast-dashboard)
  endif()
endif()
install(TARGETS ${gaitcast_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# The DDS-free core: its layers (common/CMakeLists.txt), static, with their headers under
# <gaitcast/vocabulary/...>, <gaitcast/data/...>, <gaitcast/model/...>, <gaitcast/learning/...>,
# <gaitcast/estimation/...>; gaitcast::core links them all.
set(gaitcast_core_layers vocabulary data model learning estimation)
foreach(layer ${gaitcast_core_layers})
  set_target_properties(gaitcast_${layer} PROPERTIES EXPORT_NAME ${layer})
  install(TARGETS gaitcast_${layer} EXPORT gaitcastCoreTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/common/${layer} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gaitcast
          COMPONENT dev FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(TARGETS gaitcast_core EXPORT gaitcastCoreTargets COMPONENT dev)

if(TARGET gaitcast_client)
  install(EXPORT gaitcastTargets NAMESPACE gaitcast:: DESTINATION ${GAITCAST_CMAKE_DIR} COMPONENT dev)
endif()
install(EXPORT gaitcastCoreTargets NAMESPACE gaitcast:: DESTINATION ${GAITCAST_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gaitcastConfig.cmake.in
  ${PROJECT_BINARY_DIR}/gaitcastConfig.cmake INSTALL_DESTINATION ${GAITCAST_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gaitcastConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gaitcastConfig.cmake ${PROJECT_BINARY_DIR}/gaitcastConfigVersion.cmake
        DESTINATION ${GAITCAST_CMAKE_DIR} COMPONENT dev)

set(GAITCAST_DATA_DIR ${CMAKE_INSTALL_DATADIR}/gaitcast)
install(FILES ${PROJECT_SOURCE_DIR}/services/examples/controller_example.cpp
              ${PROJECT_SOURCE_DIR}/services/examples/controller_example.c
        DESTINATION ${GAITCAST_DATA_DIR}/examples COMPONENT dev)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/services/examples/controller_example.py
        DESTINATION ${GAITCAST_DATA_DIR}/examples COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/profiles/local.xml ${PROJECT_SOURCE_DIR}/deploy/profiles/exo-labpc.xml
              ${PROJECT_SOURCE_DIR}/deploy/profiles/discovery-server.xml ${PROJECT_SOURCE_DIR}/deploy/profiles/secure.xml
              ${PROJECT_SOURCE_DIR}/deploy/profiles/exo-labpc.sysctl.conf
        DESTINATION ${GAITCAST_DATA_DIR}/profiles COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/config/ DESTINATION ${GAITCAST_DATA_DIR}/config COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/systemd/env/ DESTINATION ${GAITCAST_DATA_DIR}/env COMPONENT runtime)
# The units name /usr/local/bin (a source install); installed, they name this prefix's bindir.
file(GLOB gaitcast_units ${PROJECT_SOURCE_DIR}/deploy/systemd/*.service ${PROJECT_SOURCE_DIR}/deploy/systemd/*.target
     ${PROJECT_SOURCE_DIR}/deploy/systemd/*.path)
if(NOT TARGET gaitcast-dashboard)
  list(FILTER gaitcast_units EXCLUDE REGEX "gaitcast-dashboard[.]service$")
endif()
install(CODE "
  foreach(unit ${gaitcast_units})
    file(READ \${unit} text)
    string(REPLACE \"/usr/local/bin/\" \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/\" text \"\${text}\")
    get_filename_component(name \${unit} NAME)
    file(WRITE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/systemd/system/\${name}\" \"\${text}\")
    message(STATUS \"Installing: \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/systemd/system/\${name}\")
  endforeach()" COMPONENT runtime)
# The working default of a package install: /etc/gaitcast/gaitcast.env (the local profile) and
# its config folder /etc/gaitcast/local (deploy/debian/conffiles lists them). /etc for the /usr
# prefix (the package), PREFIX/etc for any other (a test prefix must not write the host's /etc).
set(gaitcast_local_configs encoder-bridge estimator prediction dashboard)
list(TRANSFORM gaitcast_local_configs PREPEND ${PROJECT_SOURCE_DIR}/deploy/config/local/)
list(TRANSFORM gaitcast_local_configs APPEND .json)
install(CODE "
  set(etc \"\${CMAKE_INSTALL_PREFIX}/etc\")
  if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
    set(etc /etc)
  endif()
  file(INSTALL DESTINATION \"\${etc}/gaitcast\" TYPE FILE RENAME gaitcast.env
       FILES \"${PROJECT_SOURCE_DIR}/deploy/systemd/env/local.env\")
  file(INSTALL DESTINATION \"\${etc}/gaitcast/local\" TYPE FILE FILES ${gaitcast_local_configs})" COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/systemd/gaitcast.sysusers.conf DESTINATION lib/sysusers.d
        RENAME gaitcast.conf COMPONENT runtime)
