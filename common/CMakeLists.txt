# gaitcast_core: the math core (gait model, estimator, predictor) and trial data handling.
# Links Eigen, NLopt and nlohmann-json only: no DDS, no logger (see docs/architecture.md).
add_library(gaitcast_core STATIC
  gait/gait_types.cpp
  gait/fourier.cpp
  gait/ppca.cpp
  gait/gait_model.cpp
  gait/model_io.cpp
  gait/training.cpp
  gait/adaptation.cpp
  gait/estimator_config.cpp
  gait/measurement_model.cpp
  gait/window_problem.cpp
  gait/slsqp_solver.cpp
  gait/arrival_cost.cpp
  gait/estimator.cpp
  gait/estimator_startup.cpp
  gait/estimator_events.cpp
  gait/estimator_conformance.cpp
  gait/predictor.cpp
  gait/sensed_events.cpp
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
# Installed as <gaitcast/gait/...>; "gait/..." (as inside this tree) works installed too.
target_include_directories(gaitcast_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/gaitcast>)
set_target_properties(gaitcast_core PROPERTIES EXPORT_NAME core)
# Its headers use C++17 (std::optional, string_view): consumers get it too (clang 14 defaults to C++14).
target_compile_features(gaitcast_core PUBLIC cxx_std_17)
target_link_libraries(gaitcast_core PUBLIC Eigen3::Eigen PkgConfig::NLOPT nlohmann_json::nlohmann_json)
set_target_properties(gaitcast_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(GAITCAST_BUILD_DDS)
  add_subdirectory(dds)
  add_subdirectory(runtime)
endif()

add_subdirectory(validation)
