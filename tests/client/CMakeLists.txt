# The client library (client/): its statuses against stand-ins and the real services
# (test_client), and an out-of-tree consumer built against an installed prefix (client_install).
# Domains 120-123 are reserved for these tests.
add_executable(test_client test_client.cpp)
target_link_libraries(test_client PRIVATE gaitcast::client gaitcast_system_support GTest::gtest_main)
target_include_directories(test_client PRIVATE ${PROJECT_SOURCE_DIR}/tests/system)
add_dependencies(test_client gaitcast gaitcast-encoder-bridge gaitcast-estimator gaitcast-prediction)
# One label only: gtest_discover_tests flattens a list into further properties.
gtest_discover_tests(test_client DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 90 LABELS client FIXTURES_REQUIRED system_model ENVIRONMENT "${system_test_env}")

set(client_consumer_san "")
if(GAITCAST_ASAN)
  set(client_consumer_san "-fsanitize=address,undefined")
elseif(GAITCAST_SANITIZE STREQUAL "thread")
  set(client_consumer_san "-fsanitize=thread")
endif()
# cmake --install to a temporary prefix, then consumer/ (find_package(gaitcast), C++ and C, and
# the installed Python module) against the installed services on domain 123.
add_test(NAME client_install
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/install-test
          ${system_model_dir}/model.json ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER} "${client_consumer_san}" "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(client_install PROPERTIES TIMEOUT 120 LABELS "client;deploy"
  FIXTURES_REQUIRED system_model ENVIRONMENT "${system_test_env}")

# cpack -G DEB of this build: dependencies and contents of gaitcast and gaitcast-dev (no DDS).
# Not in sanitizer builds: packages are made from plain builds, and its time (mostly
# dpkg-shlibdeps reading dpkg's database) would count twice in CI.
if(GAITCAST_SANITIZE STREQUAL "none" AND NOT GAITCAST_FUZZ)
  add_test(NAME client_package
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package-test)
  # Its .deb files stay for deploy_package_systemd (tests/deploy), which installs them.
  set_tests_properties(client_package PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77 LABELS deploy
                       FIXTURES_SETUP deb_package)
endif()
