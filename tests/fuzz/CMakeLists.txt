# Fuzz targets (docs/reliability.md, "Fuzzing"): each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput. With GAITCAST_FUZZ=ON (clang) each becomes the libFuzzer executable
# fuzz_<name> (target gaitcast_fuzzers, run by deploy/fuzz). In every other build (g++, the
# ASan/TSan builds) each becomes fuzz_<name>_replay, and the ctest fuzz_replay_<name> feeds it
# the committed seeds (corpus/<name>) and every past crash input (regressions/<name>), so the
# oracles and fixed bugs stay checked by the default test run.
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
if(GAITCAST_FUZZ)
  add_custom_target(gaitcast_fuzzers)
endif()

function(gaitcast_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  if(GAITCAST_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} fuzz_${name}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(gaitcast_fuzzers ${target})
  else()
    set(target fuzz_${name}_replay)
    add_executable(${target} fuzz_${name}.cpp replay_main.cpp)
    add_test(NAME fuzz_replay_${name}
             COMMAND ${target} ${fuzz_dir}/corpus/${name} ${fuzz_dir}/regressions/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 120 LABELS fuzz)
  endif()
  target_link_libraries(${target} PRIVATE gaitcast_core ${F_LIBS})
  target_compile_definitions(${target} PRIVATE GAITCAST_FUZZ_DATA_DIR="${fuzz_dir}/data")
endfunction()

gaitcast_add_fuzzer(trial_csv)
gaitcast_add_fuzzer(opensim)
gaitcast_add_fuzzer(events_csv)
gaitcast_add_fuzzer(model_json)
gaitcast_add_fuzzer(estimator_step)
# The services' configuration and DDS payload conversions (services/svc, prediction).
if(GAITCAST_BUILD_DDS AND TARGET gaitcast_prediction_service)
  gaitcast_add_fuzzer(service_config LIBS gaitcast_estimator_service gaitcast_prediction_service gaitcast_bridge)
  gaitcast_add_fuzzer(msg_conversions LIBS gaitcast_prediction_service)
endif()
