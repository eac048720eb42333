# Valves against seed Fig. 5 cases a-d with exact values, merging, out-of-order commands,
# causality, the counters, Forget and the refusals.
add_executable(sorting_valves_tests valve_bank_fig5_test.cc valve_bank_merge_test.cc valve_bank_order_test.cc
  valve_bank_forget_test.cc valve_bank_refusal_test.cc valve_bank_poisson_test.cc)
target_link_libraries(sorting_valves_tests PRIVATE sorter_sorting_valves GTest::gtest_main)
gtest_discover_tests(sorting_valves_tests DISCOVERY_TIMEOUT 30)
