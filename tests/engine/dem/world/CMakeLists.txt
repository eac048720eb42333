# DEM validation against exact results; the slower cases carry the physics label.
add_executable(dem_world_tests dem_world_test.cc)
target_link_libraries(dem_world_tests PRIVATE sorter_dem_world GTest::gtest_main)
gtest_discover_tests(dem_world_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 300)
# The point-sphere fast path against the general kernels (dem_world_contacts.cc).
add_executable(dem_point_path_tests dem_point_path_test.cc)
target_link_libraries(dem_point_path_tests PRIVATE sorter_dem_world GTest::gtest_main)
gtest_discover_tests(dem_point_path_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 300)
# Checkpoints of the DEM world (dem_world_state.cc): save, load into a fresh world, continue bit for bit.
add_executable(dem_world_state_tests dem_world_state_test.cc)
target_link_libraries(dem_world_state_tests PRIVATE sorter_dem_world GTest::gtest_main)
gtest_discover_tests(dem_world_state_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 300)
# The spatial reorder of the uniform point path (dem_world_order.cc): same physics, checkpoints across it.
add_executable(dem_spatial_order_tests dem_spatial_order_test.cc)
target_link_libraries(dem_spatial_order_tests PRIVATE sorter_dem_world GTest::gtest_main)
gtest_discover_tests(dem_spatial_order_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 300)
# The control stage (StepControl) and the Verlet skin's neutrality on one thread.
add_executable(dem_step_control_tests dem_step_control_test.cc)
target_link_libraries(dem_step_control_tests PRIVATE sorter_dem_world GTest::gtest_main)
gtest_discover_tests(dem_step_control_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
