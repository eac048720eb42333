# Fates and rates: the Wilson interval against exact values and an independent solution,
# rates, shares, mass recovery and purity on hand-made fate lists, refusals, NaN for empty
# classes, the running series and its stop.
add_executable(sorting_rates_tests wilson_interval_test.cc fate_counter_test.cc sorting_rates_test.cc
  rate_series_test.cc)
target_link_libraries(sorting_rates_tests PRIVATE sorter_sorting_rates GTest::gtest_main)
gtest_discover_tests(sorting_rates_tests DISCOVERY_TIMEOUT 30)
