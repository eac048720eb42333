# Tests of engine/dem/clump/ (clump templates, mass properties, shape data, library).
add_executable(dem_clump_tests
  clump_template_test.cc
  direction_table_test.cc
  mass_properties_test.cc
  shape_data_test.cc
  clump_library_test.cc)
target_link_libraries(dem_clump_tests PRIVATE sorter_dem_clump GTest::gtest_main)
# The checked-in library the tests load and regenerate.
target_compile_definitions(dem_clump_tests PRIVATE SORTER_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(dem_clump_tests DISCOVERY_TIMEOUT 30)
