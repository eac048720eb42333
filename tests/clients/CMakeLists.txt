add_executable(clients_tests
  job_format_test.cc
  progress_bar_test.cc
  result_tables_format_test.cc
  rpc_error_test.cc
  scenario_file_test.cc)
target_link_libraries(clients_tests PRIVATE sorterctl_lib GTest::gtest_main)
gtest_discover_tests(clients_tests DISCOVERY_TIMEOUT 30)

# sorterctl's transport tables (clients/sorterctl/result_tables_format.h).
add_executable(transport_clients_tests transport_format_test.cc)
target_link_libraries(transport_clients_tests PRIVATE sorterctl_lib GTest::gtest_main)
gtest_discover_tests(transport_clients_tests DISCOVERY_TIMEOUT 30)

# sorterctl's sweep table and CSV (clients/sorterctl/sweep_format.h).
add_executable(sweep_clients_tests sweep_format_test.cc)
target_link_libraries(sweep_clients_tests PRIVATE sorterctl_lib GTest::gtest_main)
gtest_discover_tests(sweep_clients_tests DISCOVERY_TIMEOUT 30)

# sorterctl's sorting tables, rates CSV and nozzle log (clients/sorterctl/sorting_format.h).
add_executable(sorting_clients_tests sorting_format_test.cc sorting_prediction_format_test.cc)
target_link_libraries(sorting_clients_tests PRIVATE sorterctl_lib GTest::gtest_main)
gtest_discover_tests(sorting_clients_tests DISCOVERY_TIMEOUT 30)

# sorterctl's tables of the calibration run kinds (clients/sorterctl/calibration_format.h).
add_executable(calibration_clients_tests calibration_format_test.cc)
target_link_libraries(calibration_clients_tests PRIVATE sorterctl_lib GTest::gtest_main)
gtest_discover_tests(calibration_clients_tests DISCOVERY_TIMEOUT 30)

# sorterctl's convergence tables (clients/sorterctl/convergence_format.h).
add_executable(convergence_clients_tests convergence_format_test.cc)
target_link_libraries(convergence_clients_tests PRIVATE sorterctl_lib GTest::gtest_main)
gtest_discover_tests(convergence_clients_tests DISCOVERY_TIMEOUT 30)
