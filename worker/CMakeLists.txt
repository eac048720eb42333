# The worker layer: compiles scenarios with the scenario compiler (scenario/), runs jobs,
# writes their results, and talks to the server.
add_library(sorter_worker_lib STATIC
  result_convert.cc
  transport_result_convert.cc
  job_runner.cc
  runners.cc
  run_adjustment.cc
  run_transport.cc
  run_scene.cc
  worker_loop.cc)
target_link_libraries(sorter_worker_lib PUBLIC sorter_scenario sorter_engine sorter_dem_transport sorter_proto sorter_result_tables gRPC::grpc++ sorter_structured_log)
target_compile_definitions(sorter_worker_lib PRIVATE SORTER_GIT_COMMIT="${SORTER_GIT_COMMIT}")

add_executable(sorter-worker worker_main.cc)
target_link_libraries(sorter-worker PRIVATE sorter_worker_lib sorter_rpc_client sorter_build_info CLI11::CLI11)
add_executable(sorter-sim sim_main.cc)
target_link_libraries(sorter-sim PRIVATE sorter_worker_lib sorter_build_info CLI11::CLI11)
set_target_properties(sorter-worker sorter-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The scene run kind (run_scene.cc) and particle snapshots (also used by transport runs).
target_sources(sorter_worker_lib PRIVATE scene_result_convert.cc snapshot_output.cc)
target_link_libraries(sorter_worker_lib PUBLIC sorter_dem_scene sorter_snapshot_file)

# The sorting run kind (run_sorting.cc): the engine's sorting run and the result file's
# nozzle log.
target_sources(sorter_worker_lib PRIVATE sorting_result_convert.cc run_sorting.cc)
target_link_libraries(sorter_worker_lib PUBLIC sorter_sorting_run sorter_nozzle_log_file)

# The calibration run kinds (run_calibration.cc): the engine's calibration experiments.
target_sources(sorter_worker_lib PRIVATE calibration_result_convert.cc run_calibration.cc)
target_link_libraries(sorter_worker_lib PUBLIC sorter_dem_calibration)

# The convergence run kind (run_convergence.cc): work-precision tables of the engine's subjects.
target_sources(sorter_worker_lib PRIVATE convergence_result_convert.cc run_convergence.cc)
target_link_libraries(sorter_worker_lib PUBLIC sorter_convergence)
