# Detection and the sorting models: exact arithmetic of line_scan and ICV, the Kalman
# filter and the assignment solver against closed forms and brute force, the tracker on
# synthetic streams with known truth, detection noise, and the nozzle choice.
add_executable(sorting_detection_tests
  synthetic_stream.cc
  line_scan_icv_test.cc
  detection_noise_test.cc
  cv_kalman_filter_test.cc
  optimal_assignment_test.cc
  tracker_config_test.cc
  track_test.cc
  tracker_test.cc
  tracker_accuracy_test.cc
  tracker_diagnostics_test.cc
  nozzle_choice_test.cc)
target_link_libraries(sorting_detection_tests PRIVATE sorter_sorting_detection GTest::gtest_main)
gtest_discover_tests(sorting_detection_tests DISCOVERY_TIMEOUT 30)
