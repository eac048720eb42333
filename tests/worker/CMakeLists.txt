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

# A scene job that diverges at run time: FAILED_PRECONDITION with the guard's message,
# and the worker runs the next job (issue 5, run-time guards).
add_executable(runaway_worker_tests runaway_job_test.cc sorting_warnings_convert_test.cc)
target_link_libraries(runaway_worker_tests PRIVATE sorter_worker_lib GTest::gtest_main)
target_compile_definitions(runaway_worker_tests PRIVATE SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(runaway_worker_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics)

# The calibration run kinds through the worker (scenarios/calibration small_*: static
# repose and plate impact into real result files).
add_executable(calibration_worker_tests calibration_job_test.cc)
target_link_libraries(calibration_worker_tests PRIVATE sorter_worker_lib GTest::gtest_main)
target_compile_definitions(calibration_worker_tests PRIVATE SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(calibration_worker_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics)

# The convergence run kind through the worker (scenarios/convergence_*.json into real
# result files: the collision and 2D-flight tables, a refused ladder).
add_executable(convergence_worker_tests convergence_job_test.cc)
target_link_libraries(convergence_worker_tests PRIVATE sorter_worker_lib GTest::gtest_main)
target_compile_definitions(convergence_worker_tests PRIVATE SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(convergence_worker_tests DISCOVERY_TIMEOUT 30)
