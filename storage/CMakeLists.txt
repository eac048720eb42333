add_library(sorter_storage STATIC
  status.cc
  sqlite_job_store.cc
  hdf5_handle.cc
  result_file.cc)
target_include_directories(sorter_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_storage PUBLIC SQLite::SQLite3 hdf5::hdf5 PRIVATE Threads::Threads)

# Result files in terms of the API messages; shared by the worker (writes) and the server
# (reads), so that both see one layout.
add_library(sorter_result_tables STATIC result_tables.cc)
target_link_libraries(sorter_result_tables PUBLIC sorter_storage sorter_proto)

# Particle snapshots (HDF5 frames + XDMF index for ParaView), written by the worker.
add_library(sorter_snapshot_file STATIC snapshot_file.cc)
target_link_libraries(sorter_snapshot_file PUBLIC sorter_storage PRIVATE hdf5::hdf5 Threads::Threads)
