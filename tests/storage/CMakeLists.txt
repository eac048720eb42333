add_executable(storage_tests
  job_store_test.cc
  result_file_test.cc)
# HDF5 is linked only to read files back independently of the code under test.
target_link_libraries(storage_tests PRIVATE sorter_storage hdf5::hdf5 GTest::gtest_main Threads::Threads)
gtest_discover_tests(storage_tests DISCOVERY_TIMEOUT 30)
