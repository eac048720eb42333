# DEM validation against exact results; the slower cases carry the physics label.
add_executable(dem_world_tests dem_world_test.cc)
target_link_libraries(dem_world_tests PRIVATE sorter_dem_world GTest::gtest_main)
gtest_discover_tests(dem_world_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 300)
