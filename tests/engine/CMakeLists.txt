# Fast unit tests of the engine.
add_executable(engine_tests
  twin_jet_test.cc
  flight_2d_test.cc
  sorter_geometry_2d_test.cc
  representative_particles_test.cc
  genetic_algorithm_test.cc
  objective_test.cc
  objective_terms_test.cc
  adjustment_table_test.cc)
target_link_libraries(engine_tests PRIVATE sorter_engine GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 30)

# Physics validation of whole runs: slower, labelled so that `ctest -L physics` selects
# them; CI runs them too (sized to fit).
add_executable(engine_physics_tests adjustment_study_test.cc work_precision_test.cc)
target_link_libraries(engine_physics_tests PRIVATE sorter_engine GTest::gtest_main)
# One ctest entry for the whole binary: the seed-trend tests share one full study run.
add_test(NAME engine_physics_tests COMMAND engine_physics_tests)
set_tests_properties(engine_physics_tests PROPERTIES LABELS physics TIMEOUT 600)

# The catalogue of stiff and extreme scenes (issue 5): `ctest -L stress`.
if(TARGET sorter_sorting_run)
  add_subdirectory(stress)
endif()
