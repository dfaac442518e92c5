# System tests: the three real services (build/bin) on loopback, driven and checked by a
# test participant and the core library in-process. Domain ids 180-209, 210-218 and 230 (issue
# 7's reliability tests), one per TEST (system_support.hpp lists them).
# A small model is trained once per build (fixture system_model) from synthetic subjects.
# The fixture also trains the same subjects walking at 0.8, 1, 1.25 and 1.5 times their
# preferred speed (model-speeds), for the speed-change fault test. Both without the uncertainty
# calibration (G10, tested in test_calibration): no service test depends on its factors, and its
# cross-validation made the fixture outlast its timeout under TSan.
set(system_model_dir ${CMAKE_CURRENT_BINARY_DIR}/model)
set(system_model_speeds_dir ${CMAKE_CURRENT_BINARY_DIR}/model-speeds)
add_test(NAME system_model
  COMMAND sh -c "rm -rf '${system_model_dir}' '${system_model_speeds_dir}' && '$<TARGET_FILE:gaitcast>' synth --subjects 8 --duration 60 --seed 3 --out '${system_model_dir}' >/dev/null && '$<TARGET_FILE:gaitcast>' train --calibration-folds 0 --data '${system_model_dir}' --out '${system_model_dir}/model.json' && '$<TARGET_FILE:gaitcast>' synth --subjects 8 --duration 60 --seed 3 --speeds 0.8,1,1.25,1.5 --out '${system_model_speeds_dir}' >/dev/null 2>&1 && '$<TARGET_FILE:gaitcast>' train --calibration-folds 0 --data '${system_model_speeds_dir}' --out '${system_model_speeds_dir}/model.json'")
set_tests_properties(system_model PROPERTIES FIXTURES_SETUP system_model TIMEOUT 60 LABELS system)

add_library(gaitcast_system_support STATIC process.cpp system_support.cpp joint_injector.cpp)
target_link_libraries(gaitcast_system_support PUBLIC gaitcast_bridge GTest::gtest)
target_compile_definitions(gaitcast_system_support PUBLIC
  GAITCAST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  GAITCAST_SYSTEM_MODEL="${system_model_dir}/model.json"
  GAITCAST_SYSTEM_MODEL_SPEEDS="${system_model_speeds_dir}/model.json")

set(system_test_env "")
if(GAITCAST_ASAN)
  set(system_test_env "ASAN_OPTIONS=new_delete_type_mismatch=0")
endif()

# Extra arguments are further test properties (e.g. RESOURCE_LOCK for tests sharing a domain).
function(gaitcast_add_system_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE gaitcast_system_support GTest::gtest_main)
  # The services must be built before these tests run.
  add_dependencies(${name} gaitcast gaitcast-encoder-bridge gaitcast-estimator gaitcast-prediction)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ${ARGN} TIMEOUT 90 LABELS system FIXTURES_REQUIRED system_model ENVIRONMENT "${system_test_env}")
endfunction()

gaitcast_add_system_test(test_end_to_end)
gaitcast_add_system_test(test_bad_samples)
gaitcast_add_system_test(test_prediction_inputs)
gaitcast_add_system_test(test_restart)
gaitcast_add_system_test(test_shards)
gaitcast_add_system_test(test_clients)
add_dependencies(test_clients gaitcast-controller-example)
# The client library's tests use this folder's fixture and support library.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/client ${CMAKE_CURRENT_BINARY_DIR}/../client)
gaitcast_add_system_test(test_config)
# Model/config file trust (issue 7 item 6): domain 230.
gaitcast_add_system_test(test_file_trust)
# Sensor faults end to end with recovery against the truth (issue 7 item 1): domains 210-218.
gaitcast_add_system_test(test_sensor_faults)
# Foot-sensor events through the services (sensed_events): both tests on domain 219, one at a time.
gaitcast_add_system_test(test_sensed_events_dds RESOURCE_LOCK dds_domain_219)
# kill -9 of the bridge / prediction service, /dev/shm of each service (issue 7 item 2): 204, 206-209 (on a private /dev/shm each).
gaitcast_add_system_test(test_crashes)
# In-process, no DDS: the bridge's sources and pipeline.
add_executable(test_bridge_pipeline test_bridge_pipeline.cpp)
target_link_libraries(test_bridge_pipeline PRIVATE gaitcast_bridge GTest::gtest GTest::gtest_main)
target_compile_definitions(test_bridge_pipeline PRIVATE GAITCAST_SYSTEM_MODEL="${system_model_dir}/model.json")
gtest_discover_tests(test_bridge_pipeline DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 60 LABELS system FIXTURES_REQUIRED system_model)
# In-process, no DDS: the bridge's simulated foot sensor and its events.* keys.
add_executable(test_bridge_foot_sensor test_bridge_foot_sensor.cpp)
target_link_libraries(test_bridge_foot_sensor PRIVATE gaitcast_bridge GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_bridge_foot_sensor DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 LABELS system)
# In-process, no DDS entities: the estimator service's fair load shedding (G31).
add_executable(test_overload_shedding test_overload_shedding.cpp)
target_link_libraries(test_overload_shedding PRIVATE gaitcast_estimator_service GTest::gtest GTest::gtest_main)
target_include_directories(test_overload_shedding PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
gtest_discover_tests(test_overload_shedding DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 LABELS system)
# G31 end to end: a step budget below the load sheds evenly, DEGRADED, and recovers (domain 130).
gaitcast_add_system_test(test_overload)
