find_package(GTest REQUIRED)
include(GoogleTest)

# gaitcast_add_test(<name> SOURCES a.cpp b.cpp [LIBS lib...])
# Every unit test knows where ../shared is so real-data tests can find it (or skip).
function(gaitcast_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE gaitcast_core GTest::gtest GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE GAITCAST_SHARED_DIR="${GAITCAST_SHARED_DIR}"
                                             GAITCAST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(unit)
add_subdirectory(fuzz)
add_subdirectory(security)
if(GAITCAST_BUILD_DDS)
  add_subdirectory(integration)
  add_subdirectory(system)
  add_subdirectory(deploy)
  add_subdirectory(reliability)
  # docs/config-reference.md is generated from the services' --help: fail when it is stale.
  add_test(NAME docs_config_reference
           COMMAND sh -c "'${CMAKE_SOURCE_DIR}/deploy/gen-config-reference' '${CMAKE_BINARY_DIR}/bin' \"$0\" && diff -u '${CMAKE_SOURCE_DIR}/docs/config-reference.md' \"$0\" || { echo 'docs/config-reference.md is stale: run deploy/gen-config-reference'; exit 1; }"
                   ${CMAKE_CURRENT_BINARY_DIR}/config-reference.md)
endif()
add_subdirectory(bench)
# CI's skip check (tests/ci/check_skips.py, .ci/run stage "skips") on hand-made reports.
add_test(NAME ci_check_skips COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ci/test_check_skips.sh)
set_tests_properties(ci_check_skips PROPERTIES TIMEOUT 30)
# The core's layers depend one way only (common/CMakeLists.txt): an upward include does not build.
add_subdirectory(ci/layering)
add_test(NAME shellcheck COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ci/shellcheck.sh)
set_tests_properties(shellcheck PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
