add_executable(clients_tests
  job_format_test.cc
  progress_bar_test.cc
  result_tables_format_test.cc
  rpc_error_test.cc
  scenario_file_test.cc)
target_link_libraries(clients_tests PRIVATE sorterctl_lib GTest::gtest_main)
gtest_discover_tests(clients_tests DISCOVERY_TIMEOUT 30)
