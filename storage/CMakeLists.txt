add_library(sorter_storage STATIC
  status.cc
  job_lifecycle.cc
  open_sqlite_job_store.cc
  sqlite_job_repository.cc
  sqlite_job_schema.cc
  sqlite_statement.cc
  hdf5_handle.cc
  hdf5_io.cc
  result_file.cc
  grid_field_file.cc)
target_include_directories(sorter_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_storage PUBLIC SQLite::SQLite3 hdf5::hdf5 PRIVATE Threads::Threads)

# Result files in terms of the API messages; shared by the worker (writes) and the server
# (reads), so that both see one layout.
add_library(sorter_result_tables STATIC result_tables.cc)
target_link_libraries(sorter_result_tables PUBLIC sorter_storage sorter_proto)

# Particle snapshots (HDF5 frames + XDMF index for ParaView), written by the worker.
add_library(sorter_snapshot_file STATIC snapshot_file.cc snapshot_scene.cc snapshot_xdmf.cc)
target_link_libraries(sorter_snapshot_file PUBLIC sorter_storage PRIVATE hdf5::hdf5 Threads::Threads)

add_subdirectory(${PROJECT_SOURCE_DIR}/tools/field_import ${CMAKE_BINARY_DIR}/tools/field_import)

# The nozzle log of sorting results (chunked, extendible columns appended in blocks and
# read in pages); written by the worker, paged by the server's ListActivations.
add_library(sorter_nozzle_log_file STATIC nozzle_log_file.cc)
target_link_libraries(sorter_nozzle_log_file PUBLIC sorter_storage sorter_proto PRIVATE hdf5::hdf5 Threads::Threads)

# Checkpoints of running jobs (docs/checkpoints.md): opaque engine state in an HDF5 file,
# written by write-then-rename; written by the server's CheckpointService, read by it too.
add_library(sorter_checkpoint_file STATIC checkpoint_file.cc)
target_link_libraries(sorter_checkpoint_file PUBLIC sorter_storage PRIVATE hdf5::hdf5 Threads::Threads)
