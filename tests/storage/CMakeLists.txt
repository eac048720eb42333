add_executable(storage_tests
  job_store_test.cc
  result_file_test.cc
  grid_field_file_test.cc)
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

# The sorting tables and the nozzle log in result files (storage/result_tables.cc,
# storage/nozzle_log_file.h); HDF5 is linked to check the log's layout independently.
add_executable(sorting_storage_tests sorting_tables_test.cc sorting_prediction_tables_test.cc)
target_link_libraries(sorting_storage_tests PRIVATE sorter_result_tables sorter_nozzle_log_file hdf5::hdf5
  GTest::gtest_main Threads::Threads)
gtest_discover_tests(sorting_storage_tests DISCOVERY_TIMEOUT 30)

# Sweep bookkeeping in the job store (parent and children, cancel cascade, finishing,
# listing by parent) and the migration of a version-1 store file.
add_executable(sweep_storage_tests sweep_job_store_test.cc)
target_link_libraries(sweep_storage_tests PRIVATE sorter_storage GTest::gtest_main Threads::Threads)
gtest_discover_tests(sweep_storage_tests DISCOVERY_TIMEOUT 30)

# The job lifecycle in the store (docs/job-lifecycle.md): retries counted apart with
# backoff, dead letter, Retry, wall-time stops, the result cache, queued and running quotas
# under concurrency, and the migration of a version-2 file.
add_executable(job_lifecycle_store_tests job_lifecycle_store_test.cc group_commit_test.cc)
target_link_libraries(job_lifecycle_store_tests PRIVATE sorter_storage GTest::gtest_main Threads::Threads)
gtest_discover_tests(job_lifecycle_store_tests DISCOVERY_TIMEOUT 30)

# Checkpoint files (storage/checkpoint_file.h): round trip, layout, replacement, damage.
add_executable(checkpoint_file_tests checkpoint_file_test.cc)
target_link_libraries(checkpoint_file_tests PRIVATE sorter_checkpoint_file hdf5::hdf5 GTest::gtest_main Threads::Threads)
gtest_discover_tests(checkpoint_file_tests DISCOVERY_TIMEOUT 30)

# Crash consistency of the job store: simulated power cuts by a test-only SQLite VFS that
# drops writes not yet synced (power_cut_vfs.h), with a negative control without fsync.
add_executable(crash_consistency_tests crash_consistency_test.cc power_cut_vfs.cc)
target_link_libraries(crash_consistency_tests PRIVATE sorter_storage SQLite::SQLite3 GTest::gtest_main Threads::Threads)
gtest_discover_tests(crash_consistency_tests DISCOVERY_TIMEOUT 30)

# The job lifecycle over a repository that fails on purpose (fault_injecting_job_repository.h):
# every mutating call failed at each write, at its commit and at each repository call must
# return the error and leave every job as it was.
add_executable(job_lifecycle_fault_tests job_lifecycle_fault_test.cc fault_injecting_job_repository.cc)
target_link_libraries(job_lifecycle_fault_tests PRIVATE sorter_storage GTest::gtest_main Threads::Threads)
gtest_discover_tests(job_lifecycle_fault_tests DISCOVERY_TIMEOUT 30)
