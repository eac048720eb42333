# Transport study: the feed inlet, edge statistics and occupancy raster against exact
# values; the trend of seed Fig. 8 on a short run (physics label).
add_executable(dem_transport_tests feed_inlet_test.cc occupancy_raster_test.cc edge_statistics_test.cc
  transport_refusal_test.cc)
target_link_libraries(dem_transport_tests PRIVATE sorter_dem_transport GTest::gtest_main)
gtest_discover_tests(dem_transport_tests DISCOVERY_TIMEOUT 30)

add_executable(dem_transport_trend_tests transport_trend_test.cc)
target_link_libraries(dem_transport_trend_tests PRIVATE sorter_dem_transport GTest::gtest_main)
gtest_discover_tests(dem_transport_trend_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 900)

# Checkpoint and resume of the study (docs/checkpoints.md): bit-identical results.
add_executable(dem_transport_resume_tests transport_resume_test.cc)
target_link_libraries(dem_transport_resume_tests PRIVATE sorter_dem_transport GTest::gtest_main)
gtest_discover_tests(dem_transport_resume_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 600)
