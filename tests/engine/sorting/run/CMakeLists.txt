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
