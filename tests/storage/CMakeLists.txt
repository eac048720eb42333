add_executable(storage_tests
  job_store_test.cc
  result_file_test.cc)
# HDF5 is linked only to read files back independently of the code under test.
target_link_libraries(storage_tests PRIVATE sorter_storage hdf5::hdf5 GTest::gtest_main Threads::Threads)
gtest_discover_tests(storage_tests DISCOVERY_TIMEOUT 30)

# The transport tables in result files (storage/result_tables.cc).
add_executable(transport_storage_tests transport_result_file_test.cc)
target_link_libraries(transport_storage_tests PRIVATE sorter_result_tables GTest::gtest_main Threads::Threads)
gtest_discover_tests(transport_storage_tests DISCOVERY_TIMEOUT 30)

# Particle snapshot files and their XDMF index (storage/snapshot_file.h); the index is
# checked by check_xdmf.py with Debian's Python (XML parser + h5py) when present.
add_executable(snapshot_file_tests snapshot_file_test.cc)
target_link_libraries(snapshot_file_tests PRIVATE sorter_snapshot_file sorter_result_tables hdf5::hdf5 GTest::gtest_main
  Threads::Threads)
target_compile_definitions(snapshot_file_tests PRIVATE SORTER_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
gtest_discover_tests(snapshot_file_tests DISCOVERY_TIMEOUT 30)
