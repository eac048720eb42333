# Tests of the DEM contact laws (engine/dem/contact): closed forms, integrated collisions,
# history, rolling stability, registry and the seed's pair table.
add_executable(dem_contact_tests
  normal_linear_test.cc
  normal_hertz_test.cc
  collision_test.cc
  tangential_coulomb_test.cc
  rolling_test.cc
  contact_model_registry_test.cc
  material_pairs_test.cc)
target_link_libraries(dem_contact_tests PRIVATE sorter_dem_contact GTest::gtest_main)
gtest_discover_tests(dem_contact_tests DISCOVERY_TIMEOUT 30)
