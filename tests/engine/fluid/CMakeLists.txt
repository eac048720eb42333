# The nozzle bar's air field and the drag law (engine/fluid): fields against analytic
# values and the 2D slice, the bar's tiling, the CSV importer on hand-written exports, and
# the drag coefficient and its exact relaxation.
add_executable(fluid_tests
  analytic_twin_jet_field_test.cc
  grid_field_test.cc
  csv_field_import_test.cc
  nozzle_bar_test.cc
  drag_law_test.cc
  drag_relaxation_test.cc
  jet_source_test.cc
  jet_slice_grid_test.cc)
target_link_libraries(fluid_tests PRIVATE sorter_fluid GTest::gtest_main)
gtest_discover_tests(fluid_tests DISCOVERY_TIMEOUT 30)

# sorter-field-import end to end (its HDF5 layout is tested in tests/storage): a Fluent
# cut plane in mm with the jet along y, and a file with a bad number, whose message must
# name the line and the column.
if(TARGET sorter-field-import)
  add_test(NAME field_import_tool.fluent_plane_mm
    COMMAND sorter-field-import --in ${CMAKE_CURRENT_SOURCE_DIR}/data/plane_mm.csv --format fluent --axis y
            --across x --scale 0.001 --out ${CMAKE_CURRENT_BINARY_DIR}/plane_mm.h5)
  set_tests_properties(field_import_tool.fluent_plane_mm PROPERTIES
    PASS_REGULAR_EXPRESSION "fluent format, 6 points -> 3 x 2 x 2 nodes \\(a, y, n\\), a 2D plane extruded")
  add_test(NAME field_import_tool.bad_value
    COMMAND sorter-field-import --in ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_value.csv --format openfoam --axis x
            --out ${CMAKE_CURRENT_BINARY_DIR}/bad_value.h5)
  set_tests_properties(field_import_tool.bad_value PROPERTIES
    PASS_REGULAR_EXPRESSION "csv line 3, column 2 \\(\"y\"\\): \"1.0e\" is not a number")
endif()
