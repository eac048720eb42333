# Calibration experiments: the fits and walls against exact values, the refusals, and the
# three experiments' trends on small beds (physics label).
add_executable(dem_calibration_tests surface_fit_test.cc drum_walls_test.cc parameter_range_test.cc
  calibration_refusal_test.cc nelder_mead_test.cc calibration_run_test.cc
  lifted_cylinder_test.cc)
target_link_libraries(dem_calibration_tests PRIVATE sorter_dem_calibration GTest::gtest_main)
gtest_discover_tests(dem_calibration_tests DISCOVERY_TIMEOUT 30)

add_executable(dem_calibration_trend_tests calibration_trend_test.cc)
target_link_libraries(dem_calibration_trend_tests PRIVATE sorter_dem_calibration GTest::gtest_main)
gtest_discover_tests(dem_calibration_trend_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 300)

# The Tab. 1 measurement (minutes): built with the tests, run by hand, not by ctest.
add_executable(dem_calibration_tab1_report tab1_report.cc)
target_link_libraries(dem_calibration_tab1_report PRIVATE sorter_dem_calibration)

# Tab. 1 recovered by the calibration's first stage (tens of minutes): run by hand.
add_executable(dem_calibration_recovery recovery_report.cc)
target_link_libraries(dem_calibration_recovery PRIVATE sorter_dem_calibration)
