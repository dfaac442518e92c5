# Load and soak (issue 7 item 4; docs/reliability.md "Soak"). The client side is a program;
# tests/reliability/soak.py starts the three services and it, samples RSS and judges.
# The soak takes minutes, so its ctest exists only with -DGAITCAST_SOAK=ON (not in the
# default run): cmake -DGAITCAST_SOAK=ON ... && ctest -L soak. CI calls the script itself
# (.ci/run, stage "soak").
add_executable(gaitcast-soak-client soak_client.cpp)
target_link_libraries(gaitcast-soak-client PRIVATE gaitcast_svc gaitcast_validation CLI11::CLI11)

# A lossy and interrupted exoskeleton <-> lab PC link (issue 13 item 4; docs/reliability.md
# "Lossy and interrupted link"): lossy_link.py runs the real services in two network
# namespaces, drops packets with nftables and judges what gaitcast-link-probe logged.
add_executable(gaitcast-link-probe link_probe.cpp)
target_link_libraries(gaitcast-link-probe PRIVATE gaitcast_svc gaitcast::client CLI11::CLI11)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# ~36 s; root only (exit 77 skipped otherwise). Serial: seven DDS processes in two namespaces.
# Not in sanitizer builds: it asserts rates, latencies and flat RSS, which ASan's slowdown and
# quarantine change; the normal build, which CI runs, tests them.
if(GAITCAST_SANITIZE STREQUAL "none" AND NOT GAITCAST_FUZZ)
  add_test(NAME reliability_lossy_link
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lossy_link.py
            --bin $<TARGET_FILE_DIR:gaitcast-estimator> --model ${CMAKE_BINARY_DIR}/tests/deploy/services/model.json
            --out ${CMAKE_CURRENT_BINARY_DIR}/lossy-link --domain 176)
  set_tests_properties(reliability_lossy_link PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                       FIXTURES_REQUIRED services_model LABELS "reliability;dds;netns;services")
endif()

option(GAITCAST_SOAK "Add the soak ctest (label soak, ~2.5 minutes)" OFF)
set(GAITCAST_SOAK_SECONDS 120 CACHE STRING "Measured seconds of the soak ctest")
if(GAITCAST_SOAK)
  add_test(NAME soak
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/soak.py --build ${CMAKE_BINARY_DIR}
            --duration ${GAITCAST_SOAK_SECONDS} --domain 231 --subjects 30 --transports udp+shm --nice -15
            --client-nice 0)
  set_tests_properties(soak PROPERTIES LABELS soak RUN_SERIAL TRUE TIMEOUT 900)
endif()
