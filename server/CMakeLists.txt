# The server layer: gRPC services over the job store (DESIGN.md §2-3). Everything but
# main() lives in a library so that tests/server can build a real server in-process.
add_library(sorter_server_lib STATIC
  grpc_status.cc
  tenant.cc
  validation_checker.cc
  scenario_validation.cc
  dem_settings_validation.cc
  transport_validation.cc
  scene_validation.cc
  job_convert.cc
  job_events.cc
  sorter_service.cc
  worker_service.cc
  lease_reaper.cc
  local_workers.cc
  server_setup.cc)
target_include_directories(sorter_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_server_lib
  PUBLIC sorter_proto grpc_health_proto sorter_storage sorter_result_tables sorter_snapshot_file sorter_dem_contact
         gRPC::grpc++ gRPC::grpc++_reflection Threads::Threads)

# CLI11 costs seconds per translation unit (STACK.md pitfall 9): only main.cc includes it.
add_executable(sorterd main.cc)
target_link_libraries(sorterd PRIVATE sorter_server_lib CLI11::CLI11)
# sorterd starts its local workers from the binary next to itself, so both land in bin/.
set_target_properties(sorterd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
