# Server tests: real SQLite files in a temp dir and a real gRPC server on 127.0.0.1:0
# in-process, built from the service classes (no mocks).

# Just the messages of grpc.reflection.v1alpha, in our own package, to talk to the
# reflection service without linking a second copy of its generated code (which would
# clash with libgrpc++_reflection's descriptors).
grpc_proto_library(server_test_proto
  IMPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOS reflection_probe.proto)

add_executable(server_tests
  scenario_validation_test.cc
  job_convert_test.cc
  job_events_test.cc
  sorter_service_test.cc
  worker_service_test.cc
  job_lifecycle_test.cc)
target_link_libraries(server_tests PRIVATE sorter_server_lib server_test_proto GTest::gtest_main Threads::Threads)
gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 30)
# The example scenarios in scenarios/ are validated as part of the tests.
target_compile_definitions(server_tests PRIVATE SORTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The transport run kind: validation, and the worker's effective scenario re-validated
# (hence the worker library too).
add_executable(transport_validation_tests transport_validation_test.cc)
target_link_libraries(transport_validation_tests PRIVATE sorter_server_lib sorter_worker_lib GTest::gtest_main)
target_compile_definitions(transport_validation_tests PRIVATE SORTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(transport_validation_tests DISCOVERY_TIMEOUT 30)

# The scene run kind's validation (server/scene_validation.h) on scenarios/scenes.
add_executable(scene_validation_tests scene_validation_test.cc)
target_link_libraries(scene_validation_tests PRIVATE sorter_server_lib GTest::gtest_main)
target_compile_definitions(scene_validation_tests PRIVATE SORTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(scene_validation_tests DISCOVERY_TIMEOUT 30)

# The sweep run kind: expansion, validation and the grid limit, the sweep table, and the
# parent/child job model through a real server (scenarios/*sweep*.json among the inputs).
add_executable(sweep_server_tests sweep_expansion_test.cc sweep_aggregation_test.cc sweep_jobs_test.cc)
target_link_libraries(sweep_server_tests PRIVATE sorter_server_lib GTest::gtest_main Threads::Threads)
target_compile_definitions(sweep_server_tests PRIVATE SORTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sweep_server_tests DISCOVERY_TIMEOUT 30)

# The sorting run kind's validation (server/sorting_validation.h), the built-in template
# counts against the engine, and the worker's effective scenarios re-validated.
add_executable(sorting_validation_tests sorting_validation_test.cc)
target_link_libraries(sorting_validation_tests PRIVATE sorter_server_lib sorter_worker_lib GTest::gtest_main)
target_compile_definitions(sorting_validation_tests PRIVATE SORTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sorting_validation_tests DISCOVERY_TIMEOUT 30)

# ListActivations over real gRPC (an in-process server) on a nozzle log written by storage/.
add_executable(list_activations_tests list_activations_test.cc)
target_link_libraries(list_activations_tests PRIVATE sorter_server_lib GTest::gtest_main Threads::Threads)
gtest_discover_tests(list_activations_tests DISCOVERY_TIMEOUT 30)

# The HTTP/JSON API and dashboard listener (server/http_*.h): the API on the real service,
# the listener over a real socket.
add_executable(http_api_tests http_status_test.cc http_api_test.cc http_server_test.cc http_metrics_test.cc)
target_link_libraries(http_api_tests PRIVATE sorter_server_lib sorter_http_lib GTest::gtest_main Threads::Threads)
gtest_discover_tests(http_api_tests DISCOVERY_TIMEOUT 30)

# The calibration run kinds' validation (server/calibration_validation.h) on
# scenarios/calibration, and the worker's effective scenarios re-validated.
add_executable(calibration_validation_tests calibration_validation_test.cc)
target_link_libraries(calibration_validation_tests PRIVATE sorter_server_lib sorter_worker_lib GTest::gtest_main)
target_compile_definitions(calibration_validation_tests PRIVATE SORTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(calibration_validation_tests DISCOVERY_TIMEOUT 30)

# The convergence run kind's validation (server/convergence_validation.h) on the
# scenarios/convergence_*.json files: ladders, subjects, each refusal naming its field.
add_executable(convergence_validation_tests convergence_validation_test.cc)
target_link_libraries(convergence_validation_tests PRIVATE sorter_server_lib GTest::gtest_main)
target_compile_definitions(convergence_validation_tests PRIVATE SORTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(convergence_validation_tests DISCOVERY_TIMEOUT 30)

# The tenants configuration and quota sizes (server/auth_config.h, server/job_quotas.h).
add_executable(auth_config_tests auth_config_test.cc)
target_link_libraries(auth_config_tests PRIVATE sorter_server_lib GTest::gtest_main)
target_compile_definitions(auth_config_tests PRIVATE SORTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(auth_config_tests DISCOVERY_TIMEOUT 30)

# sorterd links the scenario compiler without the DEM solver (scripts/check_server_links.sh).
add_test(NAME ServerLinksNoDemSolver COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_server_links.sh $<TARGET_FILE:sorterd>)

# The checkpoint service: lease fencing on upload and download, the checksum, a
# checkpoint's life (server/checkpoint_service.h).
add_executable(checkpoint_service_tests checkpoint_service_test.cc)
target_link_libraries(checkpoint_service_tests PRIVATE sorter_server_lib GTest::gtest_main)
gtest_discover_tests(checkpoint_service_tests DISCOVERY_TIMEOUT 30)
