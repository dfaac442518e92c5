# Security checks beyond the DDS Security profile (issue 7, item 6; docs/reliability.md):
# model/config file trust, and no private keys in the repository.
if(TARGET gaitcast_file_security)
  gaitcast_add_test(test_file_security SOURCES test_file_security.cpp LIBS gaitcast_file_security)
endif()

add_test(NAME security_no_private_keys COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_private_keys.sh ${CMAKE_SOURCE_DIR})
add_test(NAME security_no_private_keys_selftest COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_private_keys.sh --self-test)
set_tests_properties(security_no_private_keys security_no_private_keys_selftest PROPERTIES TIMEOUT 60 LABELS security)
