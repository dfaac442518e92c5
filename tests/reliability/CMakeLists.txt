# Load and soak (issue 7 item 4; docs/reliability.md "Soak"). The client side is a program;
# tests/reliability/soak.py starts the three services and it, samples RSS and judges.
# The soak takes minutes, so its ctest exists only with -DGAITCAST_SOAK=ON (not in the
# default run): cmake -DGAITCAST_SOAK=ON ... && ctest -L soak. CI calls the script itself
# (.ci/run, stage "soak").
add_executable(gaitcast-soak-client soak_client.cpp)
target_link_libraries(gaitcast-soak-client PRIVATE gaitcast_service_common gaitcast_validation CLI11::CLI11)

option(GAITCAST_SOAK "Add the soak ctest (label soak, ~2.5 minutes)" OFF)
set(GAITCAST_SOAK_SECONDS 120 CACHE STRING "Measured seconds of the soak ctest")
if(GAITCAST_SOAK)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME soak
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/soak.py --build ${CMAKE_BINARY_DIR}
            --duration ${GAITCAST_SOAK_SECONDS} --domain 231 --subjects 30 --transports udp+shm --nice -15
            --client-nice 0)
  set_tests_properties(soak PROPERTIES LABELS soak RUN_SERIAL TRUE TIMEOUT 900)
endif()
