# The DDS-free core, in layers that depend one way only (docs/architecture.md "Targets"):
#   vocabulary  <-  data  <-  learning  ->  model  ->  vocabulary
#                             estimation  ->  model
# Each layer's headers are reachable as "<layer>/x.hpp" only through the include folder of its own
# target (gaitcast_layer_includes), so a layer that includes one it does not link does not build
# (ctest core_layering). Links Eigen, NLopt and nlohmann-json only: no DDS, no logger.
function(gaitcast_layer_includes target layer dir)
  set(root ${PROJECT_BINARY_DIR}/layers/${layer})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${dir} ${root}/${layer} SYMBOLIC)
  # Installed as <gaitcast/<layer>/...>; "<layer>/..." (as inside this tree) works installed too.
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/gaitcast>)
  # Its headers use C++17 (std::optional, string_view): consumers get it too (clang 14 defaults to C++14).
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# Joints, legs, gait events: the names every layer shares.
add_library(gaitcast_vocabulary STATIC vocabulary/gait_types.cpp)
gaitcast_layer_includes(gaitcast_vocabulary vocabulary ${CMAKE_CURRENT_SOURCE_DIR}/vocabulary)

# Trials: reading, writing, preprocessing (filters, derivatives), synthetic walks, simulated foot sensors.
add_library(gaitcast_data STATIC
  data/sha256.cpp
  data/causal_differentiator.cpp
  data/trial_io.cpp
  data/event_sensor_sim.cpp
  data/trial_csv.cpp
  data/opensim_io.cpp
  data/dataset.cpp
  data/text_table.cpp
  data/preprocess.cpp
  data/synth.cpp
  data/synth_curves.cpp
  data/synth_subject.cpp
)
gaitcast_layer_includes(gaitcast_data data ${CMAKE_CURRENT_SOURCE_DIR}/data)
target_link_libraries(gaitcast_data PUBLIC gaitcast_vocabulary Eigen3::Eigen)

# The stride model (eq. 1-15): Fourier series of the PPCA mean and modes, event rows, its file.
add_library(gaitcast_model STATIC
  model/fourier.cpp
  model/gait_model.cpp
  model/model_io.cpp
)
gaitcast_layer_includes(gaitcast_model model ${CMAKE_CURRENT_SOURCE_DIR}/model)
target_link_libraries(gaitcast_model PUBLIC gaitcast_vocabulary Eigen3::Eigen nlohmann_json::nlohmann_json)

# Offline: PPCA (eq. 6-7), training from trials, personalization (G40-G41).
add_library(gaitcast_learning STATIC
  learning/ppca.cpp
  learning/training.cpp
  learning/adaptation.cpp
)
gaitcast_layer_includes(gaitcast_learning learning ${CMAKE_CURRENT_SOURCE_DIR}/learning)
target_link_libraries(gaitcast_learning PUBLIC gaitcast_model gaitcast_data)

# Online: the moving horizon estimator (eq. 16-24, SLSQP), sensed events (G8-G13), the predictor.
add_library(gaitcast_estimation STATIC
  estimation/estimator_config.cpp
  estimation/measurement_model.cpp
  estimation/window_problem.cpp
  estimation/slsqp_solver.cpp
  estimation/arrival_cost.cpp
  estimation/estimator.cpp
  estimation/estimator_startup.cpp
  estimation/estimator_events.cpp
  estimation/estimator_conformance.cpp
  estimation/conformance_monitor.cpp
  estimation/predictor.cpp
  estimation/sensed_events.cpp
)
gaitcast_layer_includes(gaitcast_estimation estimation ${CMAKE_CURRENT_SOURCE_DIR}/estimation)
target_link_libraries(gaitcast_estimation PUBLIC gaitcast_model PkgConfig::NLOPT)

# gaitcast::core for consumers: every layer.
add_library(gaitcast_core INTERFACE)
target_link_libraries(gaitcast_core INTERFACE gaitcast_vocabulary gaitcast_data gaitcast_model
  gaitcast_learning gaitcast_estimation)
set_target_properties(gaitcast_core PROPERTIES EXPORT_NAME core)

if(GAITCAST_BUILD_DDS)
  add_subdirectory(dds)
  add_subdirectory(runtime)
endif()

add_subdirectory(validation)
