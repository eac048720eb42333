# The scene run against exact results; the physics label as for the world's tests.
add_executable(dem_scene_tests scene_run_test.cc)
target_link_libraries(dem_scene_tests PRIVATE sorter_dem_scene GTest::gtest_main)
gtest_discover_tests(dem_scene_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 300)
