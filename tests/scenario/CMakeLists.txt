# The scenario compiler (scenario/): the cost estimate, the run kinds and the asset policy.
add_executable(scenario_tests job_cost_test.cc asset_policy_test.cc)
target_link_libraries(scenario_tests PRIVATE sorter_scenario GTest::gtest_main)
target_compile_definitions(scenario_tests PRIVATE SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(scenario_tests DISCOVERY_TIMEOUT 30)

# The estimate against measured runs (small scenarios run by the worker's RunScenario).
add_executable(scenario_cost_run_tests job_cost_runs_test.cc)
target_link_libraries(scenario_cost_run_tests PRIVATE sorter_worker_lib GTest::gtest_main)
target_compile_definitions(scenario_cost_run_tests PRIVATE SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(scenario_cost_run_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 300)
