# Deployment tests: the Fast DDS profiles in deploy/profiles, DDS Security with a test PKI,
# two hosts in network namespaces, Cyclone DDS interop, `gaitcast record`.
# Domain ids 160-179 are reserved for these tests (tests/integration uses 140-159).
# Each scenario runs twice: with a stand-in publisher/subscriber of the real IDL types
# (gaitcast-dds-probe), which checks profiles and transports on their own, and with the real
# services (the *_services tests at the end); README.md here says how they plug in.

set(deploy_dir ${CMAKE_SOURCE_DIR}/deploy)
set(deploy_out ${CMAKE_CURRENT_BINARY_DIR})

add_executable(gaitcast-dds-probe gaitcast_dds_probe.cpp)
target_link_libraries(gaitcast-dds-probe PRIVATE gaitcast_dds gaitcast_runtime gaitcast_vocabulary CLI11::CLI11)
add_executable(gaitcast-failover-probe failover_probe.cpp)
target_link_libraries(gaitcast-failover-probe PRIVATE gaitcast_dds gaitcast_runtime CLI11::CLI11)
# Read by failover_test.py (deploy_failover below).

# libfastrtps 2.9 trips ASan's new-delete-type-mismatch check (see tests/integration).
set(deploy_env "")
if(GAITCAST_ASAN)
  set(deploy_env "ASAN_OPTIONS=new_delete_type_mismatch=0")
endif()

# --- fixtures: a fresh test PKI and loopback renderings of the networked profiles ----------
add_test(NAME deploy_make_test_pki
         COMMAND ${deploy_dir}/security/make-test-pki --out ${deploy_out}/test-pki)
set_tests_properties(deploy_make_test_pki PROPERTIES FIXTURES_SETUP test_pki TIMEOUT 60
                     LABELS deploy-security)

# exo-labpc and discovery-server with every address 127.0.0.1: the same XML, validated on
# this host without leaving loopback (the two-host tests below use real veth addresses).
add_test(NAME deploy_render_loopback_profiles
         COMMAND ${deploy_dir}/profiles/render ${deploy_dir}/profiles/exo-labpc.xml
                 -o ${deploy_out}/profiles/exo-labpc-loopback.xml
                 -s GAITCAST_EXO_IP=127.0.0.1 -s GAITCAST_LABPC_IP=127.0.0.1)
add_test(NAME deploy_render_loopback_ds_profile
         COMMAND ${deploy_dir}/profiles/render ${deploy_dir}/profiles/discovery-server.xml
                 -o ${deploy_out}/profiles/discovery-server-loopback.xml
                 -s GAITCAST_EXO_IP=127.0.0.1 -s GAITCAST_LABPC_IP=127.0.0.1
                 -s GAITCAST_DS_IP=127.0.0.1)
set_tests_properties(deploy_render_loopback_profiles deploy_render_loopback_ds_profile
                     PROPERTIES FIXTURES_SETUP loopback_profiles TIMEOUT 30 LABELS deploy)

# gaitcast_add_deploy_gtest(<name> LABEL <one label> SOURCES ... [LIBS ...] [FIXTURES <one>])
# gtest_discover_tests flattens PROPERTIES into key/value pairs, so a value must be a single
# non-empty word: one label each ("deploy-security" still matches `ctest -L deploy`, which
# takes a regular expression), and optional properties only when set.
function(gaitcast_add_deploy_gtest name)
  cmake_parse_arguments(T "" "LABEL;FIXTURES" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE gaitcast_dds_test_support gaitcast_dds gaitcast_runtime gaitcast_vocabulary
                                        GTest::gtest GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE GAITCAST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             GAITCAST_DEPLOY_TEST_DIR="${deploy_out}")
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/integration)
  set(props TIMEOUT 60 LABELS ${T_LABEL})
  if(deploy_env)
    list(APPEND props ENVIRONMENT ${deploy_env})
  endif()
  if(T_FIXTURES)
    list(APPEND props FIXTURES_REQUIRED ${T_FIXTURES})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
endfunction()

gaitcast_add_deploy_gtest(test_deploy_profiles LABEL deploy SOURCES test_deploy_profiles.cpp
                          FIXTURES loopback_profiles)
gaitcast_add_deploy_gtest(test_dds_security LABEL deploy-security SOURCES test_dds_security.cpp
                          FIXTURES test_pki)
gaitcast_add_deploy_gtest(test_record_session LABEL deploy SOURCES test_record_session.cpp
                          LIBS gaitcast_record)
gaitcast_add_deploy_gtest(test_demo_summary LABEL deploy SOURCES test_demo_summary.cpp
                          LIBS gaitcast_demo_summary)

# --- Cyclone DDS interop: a C subscriber built from the same IDL by Cyclone's idlc ---------
find_program(GAITCAST_CYCLONE_IDLC idlc)
find_package(CycloneDDS QUIET)
if(GAITCAST_CYCLONE_IDLC AND CycloneDDS_FOUND)
  set(cyclone_out ${CMAKE_CURRENT_BINARY_DIR}/cyclone_idl)
  add_custom_command(
    OUTPUT ${cyclone_out}/gaitcast.c ${cyclone_out}/gaitcast.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_out}
    COMMAND ${GAITCAST_CYCLONE_IDLC} -o ${cyclone_out} ${GAITCAST_IDL_FILES}
    DEPENDS ${GAITCAST_IDL_FILES}
    COMMENT "idlc (Cyclone DDS): C types for gaitcast-cyclone-sub"
    VERBATIM)
  add_executable(gaitcast-cyclone-sub cyclone_subscriber.c ${cyclone_out}/gaitcast.c)
  target_include_directories(gaitcast-cyclone-sub PRIVATE ${cyclone_out})
  target_link_libraries(gaitcast-cyclone-sub PRIVATE CycloneDDS::ddsc)

  add_test(NAME deploy_cyclone_interop
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_interop.sh
                   $<TARGET_FILE:gaitcast-cyclone-sub> $<TARGET_FILE:gaitcast-dds-probe>)
  set_tests_properties(deploy_cyclone_interop PROPERTIES TIMEOUT 60 LABELS "deploy;dds;interop"
                       ENVIRONMENT "${deploy_env}")
else()
  message(STATUS "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found: no interop test")
endif()

# --- two hosts in network namespaces (root only; exit 77 = skipped) ------------------------
foreach(kind exo-labpc discovery-server discovery-server-xml)
  add_test(NAME deploy_two_host_${kind}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_host_test.sh ${kind}
                   $<TARGET_FILE:gaitcast-dds-probe> ${deploy_out})
  # RUN_SERIAL: fastdds discovery and the capture are cheap, but three pairs of namespaces
  # with eight DDS processes each would compete for this 2-core machine's CPU.
  set_tests_properties(deploy_two_host_${kind} PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77
                       RUN_SERIAL TRUE LABELS "deploy;dds;netns" ENVIRONMENT "${deploy_env}")
endforeach()

# --- gaitcast record with a stand-in encoder-bridge ----------------------------------------
add_test(NAME deploy_record
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_test.sh $<TARGET_FILE:gaitcast>
                 $<TARGET_FILE:gaitcast-dds-probe> ${deploy_out})
set_tests_properties(deploy_record PROPERTIES TIMEOUT 60 LABELS "deploy;dds"
                     ENVIRONMENT "${deploy_env}")

# --- systemd units and the render script's refusals ----------------------------------------
add_test(NAME deploy_systemd_verify COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_verify.sh)
set_tests_properties(deploy_systemd_verify PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77 LABELS deploy)
# The runtime .deb of client_package installed by dpkg into overlays of /etc, /usr, /var in a
# private namespace, its units verified and run as they say (package_systemd_test.sh). Plain
# builds only, like client_package.
if(GAITCAST_SANITIZE STREQUAL "none" AND NOT GAITCAST_FUZZ AND TARGET gaitcast-dashboard)
  add_test(NAME deploy_package_systemd
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_systemd_test.sh ${PROJECT_BINARY_DIR}/tests/client/package-test
                   ${deploy_out}/services/model.json ${deploy_out}/package-systemd)
  set_tests_properties(deploy_package_systemd PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77
                       FIXTURES_REQUIRED "deb_package;services_model" LABELS "deploy;dds;services")
endif()
add_test(NAME deploy_render_refuses_missing_values
         COMMAND ${deploy_dir}/profiles/render ${deploy_dir}/profiles/exo-labpc.xml
                 -o ${deploy_out}/profiles/never-written.xml -s GAITCAST_EXO_IP=10.0.0.1)
set_tests_properties(deploy_render_refuses_missing_values PROPERTIES TIMEOUT 30 LABELS deploy
                     PASS_REGULAR_EXPRESSION "needs GAITCAST_LABPC_IP")
add_test(NAME deploy_render_refuses_bad_address
         COMMAND ${deploy_dir}/profiles/render ${deploy_dir}/profiles/exo-labpc.xml
                 -o ${deploy_out}/profiles/never-written.xml
                 -s GAITCAST_EXO_IP=10.0.0.1 -s GAITCAST_LABPC_IP=lab-pc.local)
set_tests_properties(deploy_render_refuses_bad_address PROPERTIES TIMEOUT 30 LABELS deploy
                     PASS_REGULAR_EXPRESSION "is not an IPv4 address")

# --- encryption visible on the wire (capture on lo; root only) ------------------------------
add_test(NAME deploy_secure_wire
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/secure_wire_test.sh
                 $<TARGET_FILE:gaitcast-dds-probe> ${deploy_out}/test-pki)
set_tests_properties(deploy_secure_wire PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77
                     FIXTURES_REQUIRED test_pki LABELS "deploy-security;dds"
                     ENVIRONMENT "${deploy_env}")

# --- the REAL services in the deployment scenarios ------------------------------------------
# A model and two walks for them (synthetic, a few seconds), shared by the tests below.
set(services_fixture ${deploy_out}/services)
add_test(NAME deploy_services_fixture
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/services_fixture.sh $<TARGET_FILE:gaitcast> ${deploy_out})
set_tests_properties(deploy_services_fixture PROPERTIES FIXTURES_SETUP services_model TIMEOUT 60
                     LABELS deploy)
set(services_bin $<TARGET_FILE_DIR:gaitcast-estimator>)

# Readiness from gaitcast/service_status (gaitcast wait-ready, deploy/launch), domain 183. The
# timeout case waits 6 s: discovering a new participant took up to 3 s here (one announcement period).
add_test(NAME deploy_wait_ready
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wait_ready_test.sh ${CMAKE_BINARY_DIR}
                 ${services_fixture}/model.json ${deploy_out} 183)
set_tests_properties(deploy_wait_ready PROPERTIES TIMEOUT 90 FIXTURES_REQUIRED services_model
                     LABELS "deploy;dds;services" ENVIRONMENT "${deploy_env}")

# Two hosts: bridge + estimator in ns exo, prediction + the example controller in ns labpc.
foreach(kind exo-labpc discovery-server-xml)
  add_test(NAME deploy_two_host_services_${kind}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_host_services.sh ${kind} ${services_bin}
                   ${services_fixture}/model.json $<TARGET_FILE:gaitcast-dds-probe> ${deploy_out})
  set_tests_properties(deploy_two_host_services_${kind} PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77
                       RUN_SERIAL TRUE FIXTURES_REQUIRED services_model
                       LABELS "deploy;dds;netns;services" ENVIRONMENT "${deploy_env}")
endforeach()

# Fail-over: primary and standby estimator + prediction service, kill -9, return (G32).
add_test(NAME deploy_failover
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/failover_test.sh ${services_bin} ${services_fixture}/model.json ${deploy_out})
set_tests_properties(deploy_failover PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                     FIXTURES_REQUIRED services_model LABELS "deploy;dds;netns;services"
                     ENVIRONMENT "${deploy_env}")

# Cyclone DDS subscriber <- the real estimator and prediction service (domain 172).
if(TARGET gaitcast-cyclone-sub)
  add_test(NAME deploy_cyclone_interop_services
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_interop_services.sh
                   $<TARGET_FILE:gaitcast-cyclone-sub> $<TARGET_FILE:gaitcast-dds-probe> ${services_bin}
                   ${services_fixture}/model.json ${services_fixture}/walk/synth01_walk.csv)
  set_tests_properties(deploy_cyclone_interop_services PROPERTIES TIMEOUT 60
                       FIXTURES_REQUIRED services_model LABELS "deploy;dds;interop;services"
                       ENVIRONMENT "${deploy_env}")
endif()

# gaitcast record <- the real encoder-bridge; angles checked against its source (domain 175).
add_test(NAME deploy_record_services
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_services.sh $<TARGET_FILE:gaitcast>
                 $<TARGET_FILE:gaitcast-dds-probe> ${services_bin}
                 ${services_fixture}/rec/synth01_walk.csv ${deploy_out})
set_tests_properties(deploy_record_services PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED services_model
                     LABELS "deploy;dds;services" ENVIRONMENT "${deploy_env}")

# gaitcast record -> gaitcast adapt: the real encoder-bridge's replay recorded, events added as
# the .recording.json note says, adapted like the source walk (domain 181).
add_test(NAME deploy_record_adapt
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_adapt_test.sh $<TARGET_FILE:gaitcast> ${services_bin}
                 ${deploy_out})
set_tests_properties(deploy_record_adapt PROPERTIES TIMEOUT 90 LABELS "deploy;dds;services"
                     ENVIRONMENT "${deploy_env}")

# DDS Security with the real services and clients (domain 177).
add_test(NAME deploy_secure_services
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/secure_services_test.sh ${services_bin}
                 $<TARGET_FILE:gaitcast-dds-probe> ${deploy_out}/test-pki
                 ${services_fixture}/model.json ${services_fixture}/walk/synth01_walk.csv ${deploy_out})
set_tests_properties(deploy_secure_services PROPERTIES TIMEOUT 160
                     FIXTURES_REQUIRED "test_pki;services_model" LABELS "deploy-security;dds;services"
                     ENVIRONMENT "${deploy_env}")

# The demo itself, short (synthetic data, 10 s walk, domain 171): exit 0 only when the controller
# got events and replies and gaitcast demo-summary found the data consistent with the truth. Its
# model is trained without the uncertainty calibration (tested in test_calibration): under ASan
# even 2 folds made training take 70 s of the test's 90.
set(demo_env GAITCAST_BUILD_DIR=${CMAKE_BINARY_DIR} GAITCAST_DEMO_DIR=${deploy_out}/demo
             GAITCAST_DEMO_DATA=synthetic GAITCAST_DEMO_SECONDS=10 GAITCAST_DEMO_DOMAIN=171
             GAITCAST_DEMO_CALIBRATION_FOLDS=0 ${deploy_env})
add_test(NAME deploy_demo COMMAND ${CMAKE_SOURCE_DIR}/deploy/demo)
set_tests_properties(deploy_demo PROPERTIES TIMEOUT 90 LABELS "deploy;dds;services"
                     ENVIRONMENT "${demo_env}")

# The same under DDS Security (test PKI, every service its own identity, domain 178).
set(demo_secure_env GAITCAST_BUILD_DIR=${CMAKE_BINARY_DIR} GAITCAST_DEMO_DIR=${deploy_out}/demo-secure
                    GAITCAST_DEMO_DATA=synthetic GAITCAST_DEMO_SECONDS=10 GAITCAST_DEMO_DOMAIN=178
                    GAITCAST_DEMO_CALIBRATION_FOLDS=0
                    GAITCAST_DEMO_PROFILE=secure GAITCAST_DEMO_PKI=${deploy_out}/test-pki ${deploy_env})
# Retried once only when the bridge matched no reader (Fast DDS 2.9.1, docs/deployment.md §5).
add_test(NAME deploy_demo_secure COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/demo_secure_test.sh ${CMAKE_SOURCE_DIR}/deploy/demo)
set_tests_properties(deploy_demo_secure PROPERTIES TIMEOUT 150 FIXTURES_REQUIRED test_pki
                     LABELS "deploy-security;dds;services" ENVIRONMENT "${demo_secure_env}")

# gaitcast-dashboard <- the real services, two synthetic subjects (domains 134 and 135):
# the HTTP checks (401, JSON, /events rate), and the page in headless Chromium (label browser;
# Chromium is not instrumented, so it is left in the ASan stage; `-LE browser` would drop it).
# Screenshot for the docs:
# tests/deploy/dashboard_test.sh browser build/bin MODEL OUT 135 docs/figures/dashboard.png
if(TARGET gaitcast-dashboard)
  add_executable(test_dashboard_store test_dashboard_store.cpp)
  target_link_libraries(test_dashboard_store PRIVATE gaitcast_dashboard GTest::gtest GTest::gtest_main)
  target_include_directories(test_dashboard_store PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
  gtest_discover_tests(test_dashboard_store DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 30 LABELS dashboard)
  add_test(NAME deploy_dashboard_api
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_test.sh api ${services_bin}
                   ${services_fixture}/model.json ${deploy_out} 134)
  add_test(NAME deploy_dashboard_browser
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_test.sh browser ${services_bin}
                   ${services_fixture}/model.json ${deploy_out} 135)
  set_tests_properties(deploy_dashboard_api PROPERTIES TIMEOUT 90 FIXTURES_REQUIRED services_model
                       LABELS "deploy;dds;services;dashboard" ENVIRONMENT "${deploy_env}")
  set_tests_properties(deploy_dashboard_browser PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77
                       FIXTURES_REQUIRED services_model LABELS "deploy;dds;services;dashboard;browser"
                       ENVIRONMENT "${deploy_env}")
endif()
