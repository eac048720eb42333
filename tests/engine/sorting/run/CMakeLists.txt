# The sorting run: single particles through the adjusted sorter, and the seed's trends on
# a scaled mixed feed (physics label: DEM runs of seconds to a minute).
add_executable(sorting_refusal_tests sorting_refusal_test.cc)
target_link_libraries(sorting_refusal_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(sorting_refusal_tests DISCOVERY_TIMEOUT 30)

add_executable(sorting_run_tests single_particle_test.cc)
target_link_libraries(sorting_run_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(sorting_run_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 900)

add_executable(sorting_trend_tests sorting_trend_test.cc)
target_link_libraries(sorting_trend_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(sorting_trend_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 1200)

add_executable(sorting_determinism_tests sorting_determinism_test.cc)
target_link_libraries(sorting_determinism_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(sorting_determinism_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 600)

add_executable(sorting_pruning_tests sorting_pruning_test.cc)
target_link_libraries(sorting_pruning_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(sorting_pruning_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 600)

add_executable(sorting_error_budget_tests sorting_error_budget_test.cc)
target_link_libraries(sorting_error_budget_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(sorting_error_budget_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 600)

# Checkpoint and resume (docs/checkpoints.md): resumed runs equal the uninterrupted one bit
# for bit; the strong test of the state the sorting run saves.
add_executable(sorting_resume_tests sorting_resume_test.cc)
target_link_libraries(sorting_resume_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(sorting_resume_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 900)

# Not a test: the shortened full-size prediction study of issue 18 (shadow predictions and
# the tracker's diagnostics at one belt velocity); built on demand, never run by ctest.
add_executable(prediction_study prediction_study_main.cc)
target_link_libraries(prediction_study PRIVATE sorter_sorting_run GTest::gtest)

# Seed §6.3: the line scan's TNR falls with belt velocity (five scaled runs, rank correlation).
add_executable(sorting_velocity_trend_tests sorting_velocity_trend_test.cc)
target_link_libraries(sorting_velocity_trend_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(sorting_velocity_trend_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 900)

# Container capture against hand-built centre paths; the drag-area lookup of the 2D model
# against the 3D drag law and hand values (fast, no DEM).
add_executable(sorting_capture_drag_tests container_capture_test.cc effective_drag_area_test.cc)
target_link_libraries(sorting_capture_drag_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(sorting_capture_drag_tests DISCOVERY_TIMEOUT 30)

# Shadow predictions (issue 18): the recorder against hand values (fast), and the models
# compared on the same particles of a scaled run (physics label, about 20 s).
add_executable(shadow_predictions_tests shadow_predictions_test.cc)
target_link_libraries(shadow_predictions_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(shadow_predictions_tests DISCOVERY_TIMEOUT 30)

add_executable(shadow_prediction_trend_tests shadow_prediction_trend_test.cc)
target_link_libraries(shadow_prediction_trend_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(shadow_prediction_trend_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 600)

# The walled container model: its plates, and single particles thrown at the containers in
# both models (a few short DEM runs, about a second).
add_executable(sorting_walled_container_tests walled_containers_test.cc)
target_link_libraries(sorting_walled_container_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(sorting_walled_container_tests DISCOVERY_TIMEOUT 30)
# The step profile: stages in order, adding up to the wall time; peak scene size and list builds.
add_executable(sorting_step_profile_tests sorting_step_profile_test.cc)
target_link_libraries(sorting_step_profile_tests PRIVATE sorter_sorting_run GTest::gtest_main)
gtest_discover_tests(sorting_step_profile_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 600)
