# gaitcast_validation: the paper's evaluation (§V, Tables I–III, Figs. 4–7) on recorded trials.
# Core-only (Eigen, NLopt, nlohmann-json through gaitcast_core; threads for --jobs): no DDS.
find_package(Threads REQUIRED)
add_library(gaitcast_validation STATIC
  statistics.cpp
  metrics.cpp
  trial_truth.cpp
  scoring.cpp
  trial_runner.cpp
  validation.cpp
  report_json.cpp
  report_csv.cpp
  report_markdown.cpp
  lodo.cpp
  calibration.cpp
  subject_timing.cpp
  report_lodo.cpp
  peers/peer_baseline.cpp
  peers/hip_peak_detector.cpp
  peers/timer_peer.cpp
  peers/adaptive_oscillator.cpp
  peers/peer_training.cpp
  peers/peer_runner.cpp
  peers/peer_validation.cpp
  peers/peer_report.cpp
)
gaitcast_layer_includes(gaitcast_validation validation ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitcast_validation PUBLIC gaitcast_core Threads::Threads)
set_target_properties(gaitcast_validation PROPERTIES POSITION_INDEPENDENT_CODE ON)
