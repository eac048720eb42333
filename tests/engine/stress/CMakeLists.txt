# The catalogue of stiff and extreme scenes (issue 5), sized for CI (under ~90 s on one
# core); the full-size versions are scenarios/stress/*.json (scripts/run_stress.sh).
add_executable(stress_tests
  contact_stress_test.cc
  belt_stress_test.cc
  guard_stress_test.cc
  jet_stress_test.cc
  sorting_stress_test.cc)
target_link_libraries(stress_tests PRIVATE sorter_sorting_run sorter_engine GTest::gtest_main)
gtest_discover_tests(stress_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 300)
# The second label by directory: gtest_discover_tests flattens a list given in PROPERTIES.
set_property(DIRECTORY APPEND PROPERTY LABELS stress)
