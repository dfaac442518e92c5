gaitcast_add_test(test_gait_types SOURCES test_gait_types.cpp)
gaitcast_add_test(test_fourier SOURCES test_fourier.cpp)
gaitcast_add_test(test_ppca SOURCES test_ppca.cpp)
gaitcast_add_test(test_model_io SOURCES test_model_io.cpp)
gaitcast_add_test(test_gait_model SOURCES test_gait_model.cpp)
gaitcast_add_test(test_synth SOURCES test_synth.cpp test_synth_truth.cpp)
gaitcast_add_test(test_trial_io SOURCES test_trial_io.cpp test_opensim_dataset.cpp)
gaitcast_add_test(test_preprocess SOURCES test_preprocess.cpp)
gaitcast_add_test(test_window_gradient SOURCES test_window_gradient.cpp)
gaitcast_add_test(test_estimator SOURCES test_estimator.cpp)
gaitcast_add_test(test_mhe_vs_ekf SOURCES test_mhe_vs_ekf.cpp)
# Replaces malloc/calloc/realloc to count allocations, which ASan and TSan must own (the test
# segfaults under TSan and is meaningless under ASan): only in builds without a sanitizer. The
# property it checks is tested by the normal build, which CI runs.
if(GAITCAST_SANITIZE STREQUAL "none" AND NOT GAITCAST_FUZZ)
  gaitcast_add_test(test_no_allocation SOURCES test_no_allocation.cpp LIBS ${CMAKE_DL_LIBS})
endif()
gaitcast_add_test(test_causal_differentiator SOURCES test_causal_differentiator.cpp)
gaitcast_add_test(test_estimator_synth SOURCES test_estimator_synth.cpp)
gaitcast_add_test(test_predictor SOURCES test_predictor.cpp)
gaitcast_add_test(test_validation_metrics SOURCES test_validation_metrics.cpp LIBS gaitcast_validation)
gaitcast_add_test(test_loso SOURCES test_loso.cpp LIBS gaitcast_validation)
gaitcast_add_test(test_training SOURCES test_training.cpp)
gaitcast_add_test(test_validation_regression SOURCES test_validation_regression.cpp LIBS gaitcast_validation)
# Inputs found by the fuzzers (tests/fuzz/regressions), with their expected outcome.
gaitcast_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp)
gaitcast_add_test(test_estimator_faults SOURCES test_estimator_faults.cpp)
# Offline personalization (gaitcast adapt, docs/method.md G7/G8), scored with the validation library;
# the record-format test writes its folder with gaitcast record's DDS-free session code.
gaitcast_add_test(test_adaptation SOURCES test_adaptation.cpp LIBS gaitcast_validation)
gaitcast_add_test(test_adaptation_record SOURCES test_adaptation_record.cpp LIBS gaitcast_record)
add_test(NAME cli_adapt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_adapt.sh $<TARGET_FILE:gaitcast>)
set_tests_properties(cli_adapt PROPERTIES TIMEOUT 120)
gaitcast_add_test(test_personalize SOURCES test_personalize.cpp LIBS gaitcast_validation)
