# Detection and prediction for sorting (PHYSICS.md §5): the line_scan, tracking and
# ideal_constant_velocity models, detection noise, and the nozzle choice. Eigen only.
add_library(sorter_sorting_detection STATIC
  line_scan_predictor.cc
  icv_predictor.cc
  detection_noise.cc
  cv_kalman_filter.cc
  optimal_assignment.cc
  tracker_config.cc
  track.cc
  tracker.cc
  nozzle_choice.cc)
target_include_directories(sorter_sorting_detection PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_sorting_detection PUBLIC Eigen3::Eigen sorter_state_stream)
