# libgaitcast_client: the installable client library (C++ <gaitcast/client.hpp>, C
# <gaitcast/client.h>) and the Python module over its C API. Top level, not under services/:
# it is what other projects link, and it runs in their process, not as a service. Its headers
# hold no DDS type, so a consumer needs neither Fast DDS headers nor this tree's.
add_library(gaitcast_client SHARED src/client.cpp src/options.cpp src/convert.cpp src/client_c.cpp)
add_library(gaitcast::client ALIAS gaitcast_client)
target_include_directories(gaitcast_client PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# runtime/clock.hpp (header only): the services' CLOCK_MONOTONIC, so received_mono_ns
# compares with their publish_mono_ns.
target_include_directories(gaitcast_client PRIVATE ${PROJECT_BINARY_DIR}/layers/runtime)
target_link_libraries(gaitcast_client PRIVATE gaitcast_dds)
# client.hpp is C++17 (nested namespaces): a consumer's C++ gets it too (clang 14 defaults to C++14).
target_compile_features(gaitcast_client PUBLIC cxx_std_17)
target_compile_definitions(gaitcast_client PRIVATE GAITCAST_CLIENT_BUILD)
# Only the API is exported: the static DDS layer and the generated types stay inside, so they
# cannot clash with a consumer's own Fast DDS types.
set_target_properties(gaitcast_client PROPERTIES
  EXPORT_NAME client CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_options(gaitcast_client PRIVATE -Wl,--exclude-libs,ALL)

# The Python module finds the library relative to itself once installed (or through
# $GAITCAST_CLIENT_LIBRARY, as the tests do in the build tree).
set(GAITCAST_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
    "Where the Python module gaitcast_client.py is installed (relative to the prefix)")
file(RELATIVE_PATH GAITCAST_PY_TO_LIB /${GAITCAST_PYTHON_DIR} /${CMAKE_INSTALL_LIBDIR})
set(GAITCAST_CLIENT_SONAME libgaitcast_client.so.${PROJECT_VERSION_MAJOR})
configure_file(python/gaitcast_client.py ${CMAKE_CURRENT_BINARY_DIR}/python/gaitcast_client.py @ONLY)

install(TARGETS gaitcast_client EXPORT gaitcastTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT dev)
install(DIRECTORY include/gaitcast DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/python/gaitcast_client.py DESTINATION ${GAITCAST_PYTHON_DIR}
        COMPONENT runtime)
