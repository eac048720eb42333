add_executable(worker_tests scenario_convert_test.cc job_runner_test.cc)
target_link_libraries(worker_tests PRIVATE sorter_worker_lib GTest::gtest_main)
target_compile_definitions(worker_tests PRIVATE SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(worker_tests DISCOVERY_TIMEOUT 30)

# The transport run kind's mapping (worker/transport_convert.h, transport_result_convert.h).
add_executable(transport_worker_tests transport_convert_test.cc)
target_link_libraries(transport_worker_tests PRIVATE sorter_worker_lib GTest::gtest_main)
target_compile_definitions(transport_worker_tests PRIVATE SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(transport_worker_tests DISCOVERY_TIMEOUT 30)

# The scene run kind through the worker (scenarios/scenes, snapshots, refusals).
add_executable(scene_worker_tests scene_job_test.cc)
target_link_libraries(scene_worker_tests PRIVATE sorter_worker_lib GTest::gtest_main)
target_compile_definitions(scene_worker_tests PRIVATE SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(scene_worker_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics)

# The sorting run kind: its mapping (worker/sorting_convert.h, sorting_result_convert.h)
# and a one-particle job through RunScenario (result file with its nozzle log).
add_executable(sorting_worker_tests sorting_convert_test.cc sorting_job_test.cc)
target_link_libraries(sorting_worker_tests PRIVATE sorter_worker_lib GTest::gtest_main)
target_compile_definitions(sorting_worker_tests PRIVATE SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(sorting_worker_tests DISCOVERY_TIMEOUT 30)
