# DDS integration tests: real participants on loopback, each TEST on its own domain id
# (140-159, see dds_test_support.hpp), with explicit timeouts.
add_library(gaitcast_dds_test_support STATIC dds_test_support.cpp)
target_link_libraries(gaitcast_dds_test_support PUBLIC gaitcast_dds)

# libfastrtps 2.9 itself trips ASan's new-delete-type-mismatch check when a DataReader is
# deleted (inside RTPSReader::~RTPSReader, not our code); everything else stays checked.
set(dds_test_env "")
if(GAITCAST_ASAN)
  set(dds_test_env "ASAN_OPTIONS=new_delete_type_mismatch=0")
endif()

function(gaitcast_add_dds_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE gaitcast_dds_test_support gaitcast_dds gaitcast_runtime
                                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GAITCAST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # Label dds-integration (one label: gtest_discover_tests cannot pass a list; ctest -L is a
  # regex, so -L dds still selects these): they need only the DDS and runtime libraries (no
  # math core), which is what the CI's ThreadSanitizer run builds (deploy/test-sanitizers tsan-core).
  # DDS tests must not hang CI: discovery normally takes < 1 s, every wait in them is bounded.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 60 LABELS dds-integration ENVIRONMENT "${dds_test_env}")
endfunction()

gaitcast_add_dds_test(test_dds_roundtrip)
gaitcast_add_dds_test(test_request_reply)
gaitcast_add_dds_test(test_id_filter)
gaitcast_add_dds_test(test_message_bounds)
gaitcast_add_dds_test(test_dds_teardown)
gaitcast_add_dds_test(test_loopback_qos)
gaitcast_add_dds_test(test_profiles)
gaitcast_add_dds_test(test_runtime)
gaitcast_add_dds_test(test_sd_notify)
gaitcast_add_dds_test(test_type_support)
gaitcast_add_dds_test(test_ownership)

# The same IDL through Cyclone DDS's idlc (C), for applications on other DDS implementations.
find_program(CYCLONE_IDLC idlc)
find_package(CycloneDDS QUIET)
if(CYCLONE_IDLC AND CycloneDDS_FOUND)
  set(cyclone_out ${CMAKE_CURRENT_BINARY_DIR}/cyclone_idl)
  add_custom_command(
    OUTPUT ${cyclone_out}/gaitcast.c ${cyclone_out}/gaitcast.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_out}
    COMMAND ${CYCLONE_IDLC} -o ${cyclone_out} ${GAITCAST_IDL_FILES}
    DEPENDS ${GAITCAST_IDL_FILES}
    COMMENT "idlc (Cyclone DDS): generating C from ${GAITCAST_IDL_FILES}"
    VERBATIM)
  add_executable(cyclone_idl_check cyclone_idl_check.c ${cyclone_out}/gaitcast.c)
  target_include_directories(cyclone_idl_check PRIVATE ${cyclone_out})
  target_link_libraries(cyclone_idl_check PRIVATE CycloneDDS::ddsc)
  add_test(NAME cyclone_idl_check COMMAND cyclone_idl_check)
  set_tests_properties(cyclone_idl_check PROPERTIES TIMEOUT 30 LABELS dds)
else()
  message(STATUS "Cyclone DDS idlc or library not found: skipping the cyclone_idl_check test")
endif()
