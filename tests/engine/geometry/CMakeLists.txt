# Unit tests of engine/geometry (walls, contact queries, STL import, the sorter scene).
add_executable(geometry_tests
  closest_point_test.cc
  plate_test.cc
  sphere_wall_contact_test.cc
  stl_reader_test.cc
  sorter_scene_geometry_test.cc)
target_link_libraries(geometry_tests PRIVATE sorter_geometry GTest::gtest_main)
gtest_discover_tests(geometry_tests DISCOVERY_TIMEOUT 30)
