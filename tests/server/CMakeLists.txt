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
  worker_service_test.cc)
target_link_libraries(server_tests PRIVATE sorter_server_lib server_test_proto GTest::gtest_main Threads::Threads)
gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 30)
# The example scenarios in scenarios/ are validated as part of the tests.
target_compile_definitions(server_tests PRIVATE SORTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
