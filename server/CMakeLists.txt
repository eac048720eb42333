# The server layer: gRPC services over the job store (DESIGN.md §2-3). Everything but
# main() lives in a library so that tests/server can build a real server in-process.
add_library(sorter_server_lib STATIC
  grpc_status.cc
  tenant.cc
  auth_config.cc
  job_quotas.cc
  activation_paging.cc
  sweep_aggregation.cc
  sweep_jobs.cc
  job_convert.cc
  child_specs.cc
  asset_store.cc
  stored_bytes.cc
  result_retention.cc
  job_events.cc
  sorter_service.cc
  worker_service.cc
  lease_reaper.cc
  local_workers.cc
  metrics.cc
  server_setup.cc)
target_include_directories(sorter_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_server_lib
  PUBLIC sorter_proto grpc_health_proto sorter_storage sorter_result_tables sorter_snapshot_file sorter_scenario
         gRPC::grpc++ gRPC::grpc++_reflection Threads::Threads)
# Auth (tenant.h, auth_config.h): token hashes are SHA-256 from OpenSSL's libcrypto.
find_package(OpenSSL REQUIRED)
target_link_libraries(sorter_server_lib PUBLIC OpenSSL::Crypto sorter_rpc_client sorter_structured_log sorter_file_digest)
# ListActivations pages the nozzle log of result files. Validation, the cost estimate and
# the run kinds come from the scenario compiler (scenario/CMakeLists.txt), which links only
# the engine's config-level code into sorterd (no DEM solver: scripts/check_server_links.sh).
target_link_libraries(sorter_server_lib PUBLIC sorter_nozzle_log_file)
# Checkpoints of running jobs (checkpoint_service.h, docs/checkpoints.md).
target_sources(sorter_server_lib PRIVATE checkpoint_service.cc)
target_link_libraries(sorter_server_lib PUBLIC sorter_checkpoint_file)

# CLI11 costs seconds per translation unit (STACK.md pitfall 9): only main.cc includes it.
add_executable(sorterd main.cc)
target_link_libraries(sorterd PRIVATE sorter_server_lib sorter_build_info CLI11::CLI11)
target_compile_definitions(sorterd PRIVATE SORTER_VERSION="${PROJECT_VERSION}")
# sorterd starts its local workers from the binary next to itself, so both land in bin/.
set_target_properties(sorterd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The HTTP/JSON API and the dashboard (http_server.h): cpp-httplib (Debian's
# libcpp-httplib-dev, whose header declares and whose shared library implements; its
# pkg-config flags must be used, as they change class layouts), and the dashboard's files
# embedded at build time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
set(SORTER_DASHBOARD_ASSETS index.html app.js charts.js style.css)
set(SORTER_DASHBOARD_CC ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc)
list(TRANSFORM SORTER_DASHBOARD_ASSETS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/ OUTPUT_VARIABLE _dashboard_files)
list(JOIN SORTER_DASHBOARD_ASSETS "," _dashboard_names)
add_custom_command(OUTPUT ${SORTER_DASHBOARD_CC}
  COMMAND ${CMAKE_COMMAND} -DASSETS=${_dashboard_names} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/dashboard
          -DOUTPUT=${SORTER_DASHBOARD_CC} -P ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/embed_assets.cmake
  DEPENDS ${_dashboard_files} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/embed_assets.cmake
  COMMENT "Embedding the dashboard's files"
  VERBATIM)
add_library(sorter_http_lib STATIC http_status.cc http_api.cc http_server.cc ${SORTER_DASHBOARD_CC})
target_include_directories(sorter_http_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_http_lib PUBLIC sorter_proto sorter_storage sorter_structured_log gRPC::grpc++ PkgConfig::CPPHTTPLIB Threads::Threads)
target_link_libraries(sorterd PRIVATE sorter_http_lib)
