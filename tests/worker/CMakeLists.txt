add_executable(worker_tests scenario_convert_test.cc job_runner_test.cc)
target_link_libraries(worker_tests PRIVATE sorter_worker_lib GTest::gtest_main)
target_compile_definitions(worker_tests PRIVATE SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(worker_tests DISCOVERY_TIMEOUT 30)
