# gaitcast_core: the math core (gait model, estimator, predictor) and trial data handling.
# Links Eigen, NLopt and nlohmann-json only: no DDS, no logger (see docs/architecture.md).
add_library(gaitcast_core STATIC
  gait/gait_types.cpp
  data/trial_io.cpp
  data/preprocess.cpp
  data/synth.cpp
)
target_include_directories(gaitcast_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitcast_core PUBLIC Eigen3::Eigen PkgConfig::NLOPT nlohmann_json::nlohmann_json)
set_target_properties(gaitcast_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
