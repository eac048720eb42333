# sorterctl: the command-line client of SorterService. Everything but main.cc lives in
# sorterctl_lib so that tests/clients can test the formatting and file parsing directly.
add_library(sorterctl_lib STATIC
  channel.cc
  commands.cc
  job_format.cc
  progress_bar.cc
  proto_json.cc
  result_tables_format.cc
  rpc_error.cc
  scenario_file.cc
  number_format.cc
  sweep_format.cc
  sorting_format.cc
  calibration_format.cc
  convergence_format.cc
  activations_command.cc
  download_command.cc
  terminal.cc
  text_table.cc
  text_width.cc
  watch_job.cc)
target_include_directories(sorterctl_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorterctl_lib PUBLIC sorter_proto sorter_rpc_client sorter_file_digest)

# CLI11 is header-only and slow to compile: only main.cc includes it.
add_executable(sorterctl main.cc)
target_link_libraries(sorterctl PRIVATE sorterctl_lib sorter_build_info CLI11::CLI11)
set_target_properties(sorterctl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
