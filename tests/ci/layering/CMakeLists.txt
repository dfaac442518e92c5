# The core's dependency direction as a build fact (common/CMakeLists.txt): for each edge, a probe
# source in the lower layer includes a header of a layer it does not link. The probes are never
# built with the tree; ctest core_layering builds each and requires the forbidden ones to fail on
# exactly that header and the allowed ones to build (layering_probe.cmake).
set(gaitcast_layer_probes
  # name           target linked         header included                 expected
  "vocab_data      gaitcast_vocabulary   data/trial.hpp                  missing"
  "vocab_model     gaitcast_vocabulary   model/gait_model.hpp            missing"
  "data_model      gaitcast_data         model/gait_model.hpp            missing"
  "data_learning   gaitcast_data         learning/training.hpp           missing"
  "data_estimation gaitcast_data         estimation/estimator.hpp        missing"
  "model_data      gaitcast_model        data/trial.hpp                  missing"
  "model_learning  gaitcast_model        learning/ppca.hpp               missing"
  "model_estim     gaitcast_model        estimation/predictor.hpp        missing"
  "estim_learning  gaitcast_estimation   learning/training.hpp           missing"
  "estim_data      gaitcast_estimation   data/trial_io.hpp               missing"
  "learning_estim  gaitcast_learning     estimation/estimator.hpp        missing"
  "core_dds        gaitcast_core         dds/participant.hpp             missing"
  "core_runtime    gaitcast_core         runtime/logging.hpp             missing"
  "learning_ok     gaitcast_learning     learning/adaptation.hpp         builds"
  "estim_ok        gaitcast_estimation   estimation/estimator.hpp        builds"
  "validation_ok   gaitcast_validation   validation/validation.hpp       builds"
)
set(probe_args "")
foreach(row ${gaitcast_layer_probes})
  string(REGEX REPLACE " +" ";" fields "${row}")
  list(GET fields 0 name)
  list(GET fields 1 target)
  list(GET fields 2 header)
  list(GET fields 3 expected)
  if(NOT TARGET ${target})
    continue()
  endif()
  set(src ${CMAKE_CURRENT_BINARY_DIR}/probe_${name}.cpp)
  file(WRITE ${src} "#include \"${header}\"\nint gaitcast_layer_probe_${name} = 0;\n")
  add_library(layer_probe_${name} OBJECT EXCLUDE_FROM_ALL ${src})
  target_link_libraries(layer_probe_${name} PRIVATE ${target})
  list(APPEND probe_args "layer_probe_${name}:${header}:${expected}")
endforeach()
string(REPLACE ";" "," probe_list "${probe_args}")
add_test(NAME core_layering COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
  -DPROBES=${probe_list} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_probe.cmake)
# It runs the build tool in this tree: not alongside another test that does.
set_tests_properties(core_layering PROPERTIES TIMEOUT 300 RESOURCE_LOCK build_tree)
