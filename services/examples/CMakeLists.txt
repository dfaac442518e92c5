# The example controllers on the client library (C++, C; the Python one is controller_example.py)
# and the demo's logging controller, which uses the DDS layer directly.
add_executable(gaitcast-controller-example controller_example.cpp)
target_link_libraries(gaitcast-controller-example PRIVATE gaitcast::client gaitcast_runtime CLI11::CLI11)
add_executable(gaitcast-controller-example-c controller_example.c)
target_link_libraries(gaitcast-controller-example-c PRIVATE gaitcast::client)
add_executable(gaitcast-demo-logger demo_logger.cpp)
target_link_libraries(gaitcast-demo-logger PRIVATE gaitcast_svc CLI11::CLI11)
# Installed next to libgaitcast_client (cmake/install.cmake).
set_target_properties(gaitcast-controller-example gaitcast-controller-example-c PROPERTIES
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# Linked as C++: libgaitcast_client is C++, and clang's sanitizer builds link the C++ parts of
# the UBSan runtime only into C++ links.
set_target_properties(gaitcast-controller-example-c PROPERTIES LINKER_LANGUAGE CXX)
